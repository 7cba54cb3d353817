"""ICP between two RGB-D frames with Open3D: the fallback when feature matching fails.

Projective ICP on depth images (Open3D's tensor RGB-D odometry): correspondences come from
projecting one frame's points into the other's image, not from a KD-tree search, so one solve
on images resized by `scale` costs milliseconds where cloud ICP with normals costs ~0.3 s.
It runs coarse to fine over a three-level image pyramid; method=colored adds the photometric
term to the point-to-plane one (Open3D's hybrid loss).
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np
import open3d as o3d

from labelprop.config.poses import IcpConfig
from labelprop.geometry import Intrinsics
from labelprop.open3d_threads import single_threaded

ODO = o3d.t.pipelines.odometry
LOSSES = {"point_to_plane": ODO.Method.PointToPlane, "colored": ODO.Method.Hybrid}


def icp_size(intr: Intrinsics, scale: float) -> tuple[int, int]:
    return max(1, round(intr.width * scale)), max(1, round(intr.height * scale))


def icp_image(depth_m: np.ndarray, color: np.ndarray, size: tuple[int, int]) -> o3d.t.geometry.RGBDImage:
    """A frame resized to `size` (depth by nearest neighbour: never mixing across edges or holes)."""
    if size != (depth_m.shape[1], depth_m.shape[0]):
        depth_m = cv2.resize(depth_m, size, interpolation=cv2.INTER_NEAREST)
        color = cv2.resize(color, size, interpolation=cv2.INTER_AREA)
    color = np.ascontiguousarray(color, dtype=np.float32) / 255.0
    return o3d.t.geometry.RGBDImage(
        o3d.t.geometry.Image(o3d.core.Tensor(color)),
        o3d.t.geometry.Image(o3d.core.Tensor(np.ascontiguousarray(depth_m, dtype=np.float32))),
    )


@dataclass
class IcpResult:
    transform: np.ndarray  # source camera frame -> target camera frame
    fitness: float  # fraction of source pixels with a correspondence
    rmse: float  # of those correspondences, metres


def icp(
    source: o3d.t.geometry.RGBDImage,
    target: o3d.t.geometry.RGBDImage,
    intr: Intrinsics,
    init: np.ndarray,
    cfg: IcpConfig,
) -> IcpResult:
    """Point-to-plane or coloured projective ICP from `init`; `intr` is that of the resized images."""
    if cfg.method not in LOSSES:
        raise ValueError(f"odometry.icp.method must be point_to_plane or colored, found {cfg.method!r}")
    single_threaded()  # Open3D's own thread pool makes results depend on scheduling
    k = o3d.core.Tensor(np.array([[intr.fx, 0, intr.cx], [0, intr.fy, intr.cy], [0, 0, 1]], dtype=np.float64))
    iterations = int(cfg.iterations)
    criteria = [ODO.OdometryConvergenceCriteria(max(1, iterations // d)) for d in (1, 2, 4)]  # coarse to fine
    loss = ODO.OdometryLossParams(
        depth_outlier_trunc=cfg.max_distance_m, depth_huber_delta=0.99 * cfg.max_distance_m
    )  # squared loss inside (Open3D warns when equal)
    try:
        result = ODO.rgbd_odometry_multi_scale(
            source,
            target,
            k,
            o3d.core.Tensor(np.asarray(init, dtype=np.float64)),
            1.0,
            1e3,
            criteria,
            LOSSES[cfg.method],
            loss,
        )
    except RuntimeError:  # a singular system: too little structure to constrain the motion
        return IcpResult(np.asarray(init, dtype=float), 0.0, float("inf"))
    return IcpResult(result.transformation.numpy().astype(float), float(result.fitness), float(result.inlier_rmse))

"""ICP between two RGB-D frames with Open3D: the fallback when feature matching fails."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import open3d as o3d

from labelprop.geometry import Intrinsics, backproject
from labelprop.open3d_threads import single_threaded

REG = o3d.pipelines.registration


def frame_cloud(depth_m: np.ndarray, color: np.ndarray | None, intr: Intrinsics, voxel_m: float) -> o3d.geometry.PointCloud:
    """Valid-depth pixels as a voxel-downsampled cloud with normals (and colours when given)."""
    points = backproject(depth_m, intr)
    valid = depth_m > 0
    cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points[valid].astype(np.float64)))
    if color is not None:
        cloud.colors = o3d.utility.Vector3dVector(color[valid].astype(np.float64) / 255.0)
    cloud = cloud.voxel_down_sample(voxel_m)
    cloud.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=voxel_m * 3, max_nn=20))
    cloud.orient_normals_towards_camera_location(np.zeros(3))
    return cloud


@dataclass
class IcpResult:
    transform: np.ndarray  # source camera frame -> target camera frame
    fitness: float  # fraction of source points with a correspondence
    rmse: float  # of those correspondences, metres


def icp(source: o3d.geometry.PointCloud, target: o3d.geometry.PointCloud, init: np.ndarray, cfg: dict) -> IcpResult:
    """Point-to-plane or coloured ICP from `init`, coarse-to-fine over two correspondence radii."""
    single_threaded()  # Open3D's own thread pool makes results depend on scheduling
    criteria = REG.ICPConvergenceCriteria(max_iteration=cfg["iterations"])
    transform = np.asarray(init, dtype=float)
    result = None
    for radius in (2.0 * cfg["max_distance_m"], cfg["max_distance_m"]):
        if cfg["method"] == "point_to_plane":
            result = REG.registration_icp(source, target, radius, transform, REG.TransformationEstimationPointToPlane(), criteria)
        elif cfg["method"] == "colored":
            result = REG.registration_colored_icp(
                source, target, radius, transform, REG.TransformationEstimationForColoredICP(), criteria
            )
        else:
            raise ValueError(f"poses.icp.method must be point_to_plane or colored, found {cfg['method']!r}")
        transform = np.asarray(result.transformation).copy()
    return IcpResult(transform, float(result.fitness), float(result.inlier_rmse))

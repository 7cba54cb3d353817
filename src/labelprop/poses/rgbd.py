"""Open3D's dense RGB-D odometry (photometric + geometric hybrid term), for comparison.

Frame to frame on images scaled by `odometry.rgbd.scale` (cost grows with the pixel count),
initialised with the constant-velocity guess; a failed or implausible solve is handled by the
shared rule in labelprop.poses.chain.
"""

from __future__ import annotations

import cv2
import numpy as np
import open3d as o3d

from labelprop.config.poses import OdometryConfig
from labelprop.geometry import Intrinsics, invert_rigid
from labelprop.open3d_threads import single_threaded
from labelprop.poses.chain import Frame, FrameStatus

ODO = o3d.pipelines.odometry


class RgbdOdometry:
    def __init__(self, intr: Intrinsics, cfg: OdometryConfig):
        single_threaded()  # Open3D's own thread pool makes results depend on scheduling
        self.scale = float(cfg.rgbd.scale)
        small = intr.scaled(max(1, round(intr.width * self.scale)), max(1, round(intr.height * self.scale)))
        self.size = (small.width, small.height)
        self.intrinsic = o3d.camera.PinholeCameraIntrinsic(
            small.width, small.height, small.fx, small.fy, small.cx, small.cy
        )
        self.option = ODO.OdometryOption(
            iteration_number_per_pyramid_level=o3d.utility.IntVector([20, 10, 5]),
            depth_diff_max=cfg.rgbd.max_depth_diff_m,
            depth_min=cfg.min_depth_m,
            depth_max=cfg.max_depth_m,
        )
        self.prev = None
        self.prev_pose = None
        self._current = None

    @property
    def has_reference(self) -> bool:
        return self.prev is not None

    def _image(self, frame: Frame):
        color, depth = frame.color, frame.depth_m
        if self.size != (color.shape[1], color.shape[0]):  # depth: nearest, never mixing across edges or holes
            color = cv2.resize(color, self.size, interpolation=cv2.INTER_AREA)
            depth = cv2.resize(depth, self.size, interpolation=cv2.INTER_NEAREST)
        color = o3d.geometry.Image(np.ascontiguousarray(color))
        depth = o3d.geometry.Image(np.ascontiguousarray(depth, dtype=np.float32))
        return o3d.geometry.RGBDImage.create_from_color_and_depth(
            color, depth, depth_scale=1.0, depth_trunc=self.option.depth_max, convert_rgb_to_intensity=True
        )

    def estimate(self, frame: Frame, guess: np.ndarray, status: FrameStatus) -> np.ndarray | None:
        current = self._image(frame)
        self._current = current
        init = invert_rigid(guess) @ self.prev_pose  # previous camera -> current camera
        # Open3D returns the transform taking source (current) points into the target (previous) frame
        ok, transform, _ = ODO.compute_rgbd_odometry(
            current,
            self.prev,
            self.intrinsic,
            invert_rigid(init),
            ODO.RGBDOdometryJacobianFromHybridTerm(),
            self.option,
        )
        if not ok:
            return None
        status.status = "dense"
        return self.prev_pose @ np.asarray(transform)

    def commit(self, frame: Frame, pose: np.ndarray, reset: bool, status: FrameStatus) -> None:
        self.prev = self._current if self._current is not None else self._image(frame)
        self._current = None
        self.prev_pose = pose

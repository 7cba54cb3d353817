"""Feature visual odometry of paper 2, section 3.1, matched against a keyframe to limit drift.

Correspondences between the reference (key)frame and the current frame come from Shi-Tomasi
corners of the reference tracked frame by frame with Lucas-Kanade, and from SIFT/ORB keypoints
matched with FLANN. Both are lifted to 3D with depth; RANSAC over Kabsch fits gives the motion.
With too few inliers, ICP from the constant-velocity guess takes over. The reference moves to
the current frame when it yields fewer than `keyframe_min_inliers` inliers, after
`keyframe_max_gap` frames, or after a fallback; with keyframe_min_inliers larger than any
inlier count every frame is the reference (pure frame-to-frame, as in the paper).
"""

from __future__ import annotations

import numpy as np

from labelprop.geometry import Intrinsics, invert_rigid
from labelprop.poses.chain import Frame, FrameStatus
from labelprop.poses.features import DescriptorMatcher, Keypoints, detect_corners, track_lk
from labelprop.poses.icp import frame_cloud, icp
from labelprop.poses.rigid import ransac_rigid


def lift(points: np.ndarray, depth_m: np.ndarray, intr: Intrinsics, edge_ratio: float = 0.03) -> tuple[np.ndarray, np.ndarray]:
    """Pixels (N, 2) -> camera points (N, 3) and a validity mask.

    Depth is interpolated bilinearly at the sub-pixel position. A point is valid where its 3x3
    depth neighbourhood is complete and within `edge_ratio` of the centre depth: depth edges (and
    colour/depth misregistration there) give unreliable 3D.
    """
    h, w = depth_m.shape
    u = np.rint(points[:, 0]).astype(int)
    v = np.rint(points[:, 1]).astype(int)
    inside = (u >= 1) & (u < w - 1) & (v >= 1) & (v < h - 1)
    u, v = np.where(inside, u, 1), np.where(inside, v, 1)
    z = depth_m[v, u]
    patch = np.stack([depth_m[v + dv, u + du] for dv in (-1, 0, 1) for du in (-1, 0, 1)], axis=1)
    valid = inside & (z > 0) & (patch.min(axis=1) > 0) & (np.abs(patch - z[:, None]).max(axis=1) <= edge_ratio * z)
    x0 = np.clip(np.floor(points[:, 0]).astype(int), 0, w - 2)
    y0 = np.clip(np.floor(points[:, 1]).astype(int), 0, h - 2)
    fx = np.clip(points[:, 0] - x0, 0, 1)
    fy = np.clip(points[:, 1] - y0, 0, 1)
    z = (
        depth_m[y0, x0] * (1 - fx) * (1 - fy) + depth_m[y0, x0 + 1] * fx * (1 - fy)
        + depth_m[y0 + 1, x0] * (1 - fx) * fy + depth_m[y0 + 1, x0 + 1] * fx * fy
    )
    xyz = np.stack([(points[:, 0] - intr.cx) * z / intr.fx, (points[:, 1] - intr.cy) * z / intr.fy, z], axis=1)
    return xyz.astype(np.float64), valid


class _Reference:
    def __init__(self, frame: Frame, pose: np.ndarray, corners: np.ndarray, corners_xyz: np.ndarray, keypoints: Keypoints, kp_xyz, kp_valid):
        self.frame, self.pose = frame, pose
        self.corners_xyz = corners_xyz  # 3D of the valid corners, reference camera frame
        self.tracks = corners  # their positions in the latest committed frame
        self.alive = np.ones(len(corners), bool)
        self.keypoints = Keypoints(keypoints.points[kp_valid], None if keypoints.descriptors is None else keypoints.descriptors[kp_valid])
        self.kp_xyz = kp_xyz[kp_valid]
        self.age = 0
        self._cloud = None

    def cloud(self, intr: Intrinsics, icp_cfg: dict):
        if self._cloud is None:
            self._cloud = frame_cloud(self.frame.depth_m, self.frame.color, intr, icp_cfg["voxel_m"])
        return self._cloud


class FeatureOdometry:
    """Estimator for chain_trajectory (see labelprop.poses.chain)."""

    def __init__(self, intr: Intrinsics, cfg: dict):
        self.intr, self.cfg = intr, cfg
        self.fcfg, self.rcfg, self.icfg = cfg["features"], cfg["ransac"], cfg["icp"]
        self.matcher = DescriptorMatcher(self.fcfg)
        self.rng = np.random.default_rng(self.rcfg["seed"])
        self.ref: _Reference | None = None
        self.prev_gray = None
        self._current: tuple | None = None  # (tracked positions, ok, keypoints) of the frame being estimated

    @property
    def has_reference(self) -> bool:
        return self.ref is not None

    def estimate(self, frame: Frame, guess: np.ndarray, status: FrameStatus) -> np.ndarray | None:
        ref = self.ref
        tracked, ok = track_lk(self.prev_gray, frame.gray, ref.tracks, self.fcfg)
        ok &= ref.alive
        keypoints = self.matcher.describe(frame.gray, (frame.depth_m > 0).astype(np.uint8))
        self._current = (tracked, ok, keypoints)
        src, dst = [], []
        xyz, valid = lift(tracked[ok], frame.depth_m, self.intr)
        src.append(ref.corners_xyz[ok][valid])
        dst.append(xyz[valid])
        ia, ib = self.matcher.match(ref.keypoints, keypoints)
        if len(ia):
            xyz, valid = lift(keypoints.points[ib], frame.depth_m, self.intr)
            src.append(ref.kp_xyz[ia][valid])
            dst.append(xyz[valid])
        src, dst = np.concatenate(src), np.concatenate(dst)
        status.correspondences = len(src)
        fit = ransac_rigid(src, dst, self.rcfg["threshold_m"], self.rcfg["iterations"], self.rcfg["refine_rounds"], self.rng)
        status.inliers = 0 if fit is None else fit.n_inliers
        enough = fit is not None and fit.n_inliers >= self.rcfg["min_inliers"] and fit.n_inliers >= self.rcfg["min_inlier_ratio"] * len(src)
        if enough and not self.icfg["refine"]:
            status.status = "tracked"
            return ref.pose @ invert_rigid(fit.transform)
        # ICP: the RANSAC motion when it is good, else the constant-velocity guess (paper: previous motion)
        init = fit.transform if enough else invert_rigid(guess) @ ref.pose
        result = icp(ref.cloud(self.intr, self.icfg), frame_cloud(frame.depth_m, frame.color, self.intr, self.icfg["voxel_m"]), init, self.icfg)
        status.icp_fitness = result.fitness
        if result.fitness < self.icfg["min_fitness"]:
            return None if not enough else ref.pose @ invert_rigid(fit.transform)
        status.status = "tracked" if enough else "icp"
        return ref.pose @ invert_rigid(result.transform)

    def commit(self, frame: Frame, pose: np.ndarray, reset: bool, status: FrameStatus) -> None:
        ref = self.ref
        keypoints = None if self._current is None else self._current[2]
        if not reset and ref is not None:
            ref.age += 1
            tracked, ok, _ = self._current
            reset = (
                status.status != "tracked"
                or status.inliers < self.cfg["keyframe_min_inliers"]
                or ref.age >= self.cfg["keyframe_max_gap"]
            )
            if not reset:
                ref.tracks, ref.alive = tracked, ok
        if reset:
            if keypoints is None:
                keypoints = self.matcher.describe(frame.gray, (frame.depth_m > 0).astype(np.uint8))
            corners = detect_corners(frame.gray, self.fcfg, (frame.depth_m > 0).astype(np.uint8))
            corners_xyz, valid = lift(corners, frame.depth_m, self.intr)
            kp_xyz, kp_valid = lift(keypoints.points, frame.depth_m, self.intr)
            self.ref = _Reference(frame, pose, corners[valid], corners_xyz[valid], keypoints, kp_xyz, kp_valid)
            status.keyframe = True
        self.prev_gray = frame.gray
        self._current = None

"""Feature visual odometry of paper 2, section 3.1, matched against a keyframe to limit drift.

Correspondences between the reference (key)frame and the current frame come from Shi-Tomasi
corners of the reference tracked frame by frame with Lucas-Kanade, lifted to 3D with depth;
RANSAC over Kabsch fits gives the motion. Only when the tracks give too few inliers are SIFT/ORB
keypoints matched with FLANN added (detecting and describing costs twice the tracking), and
with still too few, projective ICP from the constant-velocity guess takes over. The reference
moves to the current frame when it yields fewer than `keyframe_min_inliers` inliers, after
`keyframe_max_gap` frames, or after a fallback; with keyframe_min_inliers larger than any
inlier count every frame is the reference (pure frame-to-frame, as in the paper).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from labelprop.config.poses import OdometryConfig
from labelprop.geometry import Intrinsics, invert_rigid
from labelprop.poses.chain import Frame, FrameStatus
from labelprop.poses.correspondences import DescriptorMatcher, Keypoints, detect_corners, track_lk
from labelprop.poses.icp import icp, icp_image, icp_size
from labelprop.poses.rigid import RigidFit, ransac_rigid

KEYPOINT_USE = ("fallback", "always")  # when descriptor matches join the tracked corners


def lift(
    points: np.ndarray, depth_m: np.ndarray, intr: Intrinsics, edge_ratio: float = 0.03
) -> tuple[np.ndarray, np.ndarray]:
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
        depth_m[y0, x0] * (1 - fx) * (1 - fy)
        + depth_m[y0, x0 + 1] * fx * (1 - fy)
        + depth_m[y0 + 1, x0] * (1 - fx) * fy
        + depth_m[y0 + 1, x0 + 1] * fx * fy
    )
    xyz = np.stack([(points[:, 0] - intr.cx) * z / intr.fx, (points[:, 1] - intr.cy) * z / intr.fy, z], axis=1)
    return xyz.astype(np.float64), valid


def depth_mask(frame: Frame) -> np.ndarray:
    return (frame.depth_m > 0).astype(np.uint8)


class _FrameData:
    """What a fallback computes for a frame (keypoints, ICP image), kept in case the frame
    becomes the reference so that it is never computed twice."""

    def __init__(self, frame: Frame):
        self.frame = frame
        self.keypoints: Keypoints | None = None
        self.image = None

    def described(self, matcher: DescriptorMatcher) -> Keypoints:
        if self.keypoints is None:
            self.keypoints = matcher.describe(self.frame.gray, depth_mask(self.frame))
        return self.keypoints

    def icp_image(self, size):
        if self.image is None:
            self.image = icp_image(self.frame.depth_m, self.frame.color, size)
        return self.image


class _Reference:
    def __init__(self, data: _FrameData, pose: np.ndarray, corners: np.ndarray, corners_xyz: np.ndarray):
        self.data, self.pose = data, pose
        self.corners_xyz = corners_xyz  # 3D of the valid corners, reference camera frame
        self.tracks = corners  # their positions in the latest committed frame
        self.alive = np.ones(len(corners), bool)
        self.age = 0
        self._keypoints = None

    def keypoints(self, matcher: DescriptorMatcher, intr: Intrinsics) -> tuple[Keypoints, np.ndarray]:
        """The reference's keypoints with valid 3D, and that 3D (described on first use)."""
        if self._keypoints is None:
            keypoints = self.data.described(matcher)
            xyz, valid = lift(keypoints.points, self.data.frame.depth_m, intr)
            descriptors = None if keypoints.descriptors is None else keypoints.descriptors[valid]
            self._keypoints = (Keypoints(keypoints.points[valid], descriptors), xyz[valid])
        return self._keypoints


@dataclass
class _Pairs:
    """3D-3D correspondences, reference camera (src) to current camera (dst)."""

    src: np.ndarray
    dst: np.ndarray

    def add(self, src: np.ndarray, dst: np.ndarray) -> "_Pairs":
        return _Pairs(np.concatenate([self.src, src]), np.concatenate([self.dst, dst]))


class FeatureOdometry:
    """Estimator for chain_trajectory (see labelprop.poses.chain)."""

    def __init__(self, intr: Intrinsics, cfg: OdometryConfig):
        self.intr, self.cfg = intr, cfg
        self.fcfg, self.rcfg, self.icfg = cfg.features, cfg.ransac, cfg.icp
        if self.fcfg.keypoints not in KEYPOINT_USE:
            raise ValueError(
                f"odometry.features.keypoints must be one of {KEYPOINT_USE}, found {self.fcfg.keypoints!r}"
            )
        self.matcher = DescriptorMatcher(self.fcfg)
        self.rng = np.random.default_rng(self.rcfg.seed)
        self.icp_size = icp_size(intr, float(self.icfg.scale))
        self.icp_intr = intr.scaled(*self.icp_size)
        self.ref: _Reference | None = None
        self.prev_gray = None
        self._current: tuple | None = None  # (frame data, tracked positions, ok) of the frame being estimated

    @property
    def has_reference(self) -> bool:
        return self.ref is not None

    def estimate(self, frame: Frame, guess: np.ndarray, status: FrameStatus) -> np.ndarray | None:
        ref = self.ref
        data = _FrameData(frame)
        tracked, ok = track_lk(self.prev_gray, frame.gray, ref.tracks, self.fcfg)
        ok &= ref.alive
        self._current = (data, tracked, ok)
        xyz, valid = lift(tracked[ok], frame.depth_m, self.intr)
        pairs = _Pairs(ref.corners_xyz[ok][valid], xyz[valid])
        fit = self._fit(pairs)
        always = self.fcfg.keypoints == "always"
        if (always or not self._enough(fit, pairs)) and self.matcher.detector is not None:
            pairs = pairs.add(*self._keypoint_pairs(data))
            fit = self._fit(pairs)
        status.correspondences = len(pairs.src)
        status.inliers = 0 if fit is None else fit.n_inliers
        enough = self._enough(fit, pairs)
        if enough and not self.icfg.refine:
            status.status = "tracked"
            return ref.pose @ invert_rigid(fit.transform)
        # ICP: the RANSAC motion when it is good, else the constant-velocity guess (paper: previous motion)
        init = fit.transform if enough else invert_rigid(guess) @ ref.pose
        result = icp(ref.data.icp_image(self.icp_size), data.icp_image(self.icp_size), self.icp_intr, init, self.icfg)
        status.icp_fitness = result.fitness
        if result.fitness < self.icfg.min_fitness:
            return None if not enough else ref.pose @ invert_rigid(fit.transform)
        status.status = "tracked" if enough else "icp"
        return ref.pose @ invert_rigid(result.transform)

    def _fit(self, pairs: _Pairs) -> RigidFit | None:
        r = self.rcfg
        return ransac_rigid(pairs.src, pairs.dst, r.threshold_m, r.iterations, r.refine_rounds, self.rng)

    def _enough(self, fit: RigidFit | None, pairs: _Pairs) -> bool:
        r = self.rcfg
        return (
            fit is not None and fit.n_inliers >= r.min_inliers and fit.n_inliers >= r.min_inlier_ratio * len(pairs.src)
        )

    def _keypoint_pairs(self, data: _FrameData) -> tuple[np.ndarray, np.ndarray]:
        """Descriptor matches between the reference's keypoints and the current frame's, in 3D."""
        ref_keypoints, ref_xyz = self.ref.keypoints(self.matcher, self.intr)
        keypoints = data.described(self.matcher)
        ia, ib = self.matcher.match(ref_keypoints, keypoints)
        xyz, valid = lift(keypoints.points[ib], data.frame.depth_m, self.intr)
        return ref_xyz[ia][valid], xyz[valid]

    def commit(self, frame: Frame, pose: np.ndarray, reset: bool, status: FrameStatus) -> None:
        ref = self.ref
        if self._current is None:  # no estimate for this frame (the first one)
            self._current = (_FrameData(frame), None, None)
        data, tracked, ok = self._current
        if not reset and ref is not None:
            ref.age += 1
            reset = (
                status.status != "tracked"
                or status.inliers < self.cfg.keyframe_min_inliers
                or ref.age >= self.cfg.keyframe_max_gap
            )
            if not reset:
                ref.tracks, ref.alive = tracked, ok
        if reset:
            corners = detect_corners(frame.gray, self.fcfg, depth_mask(frame))
            corners_xyz, valid = lift(corners, frame.depth_m, self.intr)
            self.ref = _Reference(data, pose, corners[valid], corners_xyz[valid])
            status.keyframe = True
        self.prev_gray = frame.gray
        self._current = None

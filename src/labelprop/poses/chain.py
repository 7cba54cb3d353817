"""Chain frame-to-frame estimates into a trajectory, with the bad-input rule shared by every method.

Rule for frames that cannot be tracked (documented in docs/poses.md): a frame with too
little valid depth, a frame identical to the previous one (a repeated sensor frame), or a frame
that neither the method nor its fallback can register (or whose motion is implausible at
sensor rate) gets the constant-velocity guess, i.e. the previous frame's motion applied once
more. It is logged with its frame id and flagged in the status list (never a silent identity).
"""

from __future__ import annotations

import logging
from dataclasses import asdict, dataclass, field
from typing import Iterable, Protocol

import cv2
import numpy as np
from tqdm import tqdm

from labelprop.config.poses import OdometryConfig
from labelprop.geometry import invert_rigid
from labelprop.poses.rigid import nearest_rigid

log = logging.getLogger("labelprop.poses")

FLAGS = ("insufficient_depth", "identical_frame", "tracking_lost")


@dataclass
class Frame:
    frame_id: str
    color: np.ndarray  # (H, W, 3) uint8 RGB
    depth_m: np.ndarray  # (H, W) float32 metres, 0 where missing or out of range
    gray: np.ndarray = field(init=False)

    def __post_init__(self):
        self.gray = cv2.cvtColor(self.color, cv2.COLOR_RGB2GRAY) if self.color.ndim == 3 else self.color

    @property
    def valid_fraction(self) -> float:
        return float(np.count_nonzero(self.depth_m)) / self.depth_m.size


def make_frame(frame_id: str, color: np.ndarray, depth_m: np.ndarray, min_depth: float, max_depth: float) -> Frame:
    """A frame with depth outside [min_depth, max_depth] set to 0 (missing)."""
    depth = np.where((depth_m >= min_depth) & (depth_m <= max_depth), depth_m, 0).astype(np.float32)
    return Frame(str(frame_id), color, depth)


@dataclass
class FrameStatus:
    frame_id: str
    status: str = "tracked"  # anchor | tracked (features + RANSAC) | icp (fallback) | dense (RGB-D odometry) | guessed
    flag: str = ""  # "" or one of FLAGS: why the pose is a constant-velocity guess
    correspondences: int = 0  # 3D-3D correspondences given to RANSAC
    inliers: int = 0
    icp_fitness: float | None = None
    keyframe: bool = False  # this frame became the reference later frames are matched against

    def to_dict(self) -> dict:
        return asdict(self)


class Estimator(Protocol):
    has_reference: bool

    def estimate(self, frame: Frame, guess: np.ndarray, status: FrameStatus) -> np.ndarray | None:
        """Camera-to-first-camera pose of `frame` (guess = constant-velocity prediction), or None if lost."""

    def commit(self, frame: Frame, pose: np.ndarray, reset: bool, status: FrameStatus) -> None:
        """Accept `pose` for `frame`; reset=True makes the frame the new reference."""


def rotation_deg(transform: np.ndarray) -> float:
    cos = (np.trace(transform[:3, :3]) - 1.0) / 2.0
    return float(np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))))


def plausible(motion: np.ndarray, cfg: OdometryConfig) -> bool:
    """Finite, and within the per-frame translation and rotation a hand-held sensor can make."""
    if not np.all(np.isfinite(motion)) or not np.allclose(motion[:3, :3].T @ motion[:3, :3], np.eye(3), atol=1e-4):
        return False
    return bool(np.linalg.norm(motion[:3, 3]) <= cfg.max_translation_m and rotation_deg(motion) <= cfg.max_rotation_deg)


def chain_trajectory(frames: Iterable[Frame], estimator: Estimator, cfg: OdometryConfig, total: int | None = None):
    """Run `estimator` over the frames; returns (poses (N, 4, 4) relative to the first, statuses)."""
    poses, statuses = [], []
    velocity = np.eye(4)
    previous: Frame | None = None
    for frame in tqdm(frames, total=total, desc="poses", mininterval=5.0):
        status = FrameStatus(frame.frame_id)
        guess = poses[-1] @ velocity if poses else np.eye(4)
        pose = None
        if frame.valid_fraction < cfg.min_valid_depth:
            status.flag = "insufficient_depth"
        elif previous is not None and _identical(previous, frame, cfg.identical_threshold):
            status.flag = "identical_frame"
        elif not estimator.has_reference:
            pose = guess
            status.status = "anchor" if not poses else "guessed"
            estimator.commit(frame, pose, True, status)
        else:
            pose = estimator.estimate(frame, guess, status)
            if pose is not None and np.all(np.isfinite(pose)):
                pose = nearest_rigid(pose)
            if pose is not None and not plausible(invert_rigid(poses[-1]) @ pose, cfg):
                log.warning("frame %s: implausible motion rejected", frame.frame_id)
                pose = None
            if pose is None:
                status.flag = "tracking_lost"
            else:
                estimator.commit(frame, pose, False, status)
        if status.flag:
            pose = guess
            status.status = "guessed"
            log.warning("frame %s: %s, constant-velocity pose used", frame.frame_id, status.flag.replace("_", " "))
            if status.flag == "tracking_lost":
                estimator.commit(frame, pose, True, status)  # restart tracking from this frame
        pose = nearest_rigid(pose)
        if poses:
            velocity = invert_rigid(poses[-1]) @ pose
        poses.append(pose)
        statuses.append(status)
        previous = frame
    return np.stack(poses), statuses


def _identical(a: Frame, b: Frame, threshold: float) -> bool:
    if a.gray.shape != b.gray.shape:
        return False
    diff = cv2.absdiff(a.gray, b.gray)
    return float(diff.mean()) < threshold and np.array_equal(a.depth_m, b.depth_m)


def anchor_trajectory(poses: np.ndarray, anchor: np.ndarray | None) -> np.ndarray:
    """Camera-to-world poses: the relative trajectory placed at `anchor` (the identity if None)."""
    return poses if anchor is None else np.einsum("ij,njk->nik", anchor, poses)

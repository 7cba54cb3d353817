"""The poses stage on a frame store: estimate, anchor, and write the trajectory plus its status file."""

from __future__ import annotations

import json
import logging
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from labelprop.config.poses import OdometryConfig
from labelprop.geometry import Intrinsics
from labelprop.io import FrameStore, atomic_write_text, write_tum_poses
from labelprop.poses.chain import FrameStatus, anchor_trajectory, chain_trajectory, make_frame
from labelprop.poses.odometry import FeatureOdometry
from labelprop.poses.rgbd import RgbdOdometry

log = logging.getLogger("labelprop.poses")

METHODS = ("gt", "odometry", "rgbd_odometry")
ESTIMATED = ("odometry", "rgbd_odometry")


@dataclass
class PoseResult:
    method: str
    frame_ids: list[str]
    timestamps: list[float]
    poses: np.ndarray  # (N, 4, 4) camera-to-world
    statuses: list[FrameStatus]
    anchor: str  # what the first pose is: "gt_first" or "identity"

    def summary(self) -> dict:
        counts = Counter(s.flag or s.status for s in self.statuses)
        return {
            "method": self.method,
            "anchor": self.anchor,
            "frames": len(self.frame_ids),
            "counts": dict(sorted(counts.items())),
        }


def make_estimator(method: str, intr: Intrinsics, cfg: OdometryConfig):
    if method == "odometry":
        return FeatureOdometry(intr, cfg)
    if method == "rgbd_odometry":
        return RgbdOdometry(intr, cfg)
    raise ValueError(f"poses method must be one of {ESTIMATED} to estimate, found {method!r}")


def estimate_frames(
    frames, intr: Intrinsics, method: str, cfg: OdometryConfig, anchor: np.ndarray | None = None, total=None
):
    """(frame_id, color, depth_m) triples -> (camera-to-world poses, statuses)."""
    made = (make_frame(f, c, d, cfg.min_depth_m, cfg.max_depth_m) for f, c, d in frames)
    poses, statuses = chain_trajectory(made, make_estimator(method, intr, cfg), cfg, total=total)
    return anchor_trajectory(poses, anchor), statuses


def estimate_store(store: FrameStore, method: str, cfg: OdometryConfig) -> PoseResult:
    """Estimate the trajectory of a frame store; anchored at its first gt pose when it has one (cfg.anchor)."""
    if cfg.anchor not in ("gt_first", "identity"):
        raise ValueError(f"odometry.anchor must be gt_first or identity, found {cfg.anchor!r}")
    anchor = None
    if cfg.anchor == "gt_first" and store.meta.has_poses:
        anchor = store.poses_gt()[store.frame_ids[0]]
    frames = ((f, store.color(f), store.depth_m(f)) for f in store.frame_ids)
    poses, statuses = estimate_frames(frames, store.intrinsics, method, cfg, anchor, total=len(store.frame_ids))
    result = PoseResult(
        method,
        list(store.frame_ids),
        list(store.meta.timestamps),
        poses,
        statuses,
        "identity" if anchor is None else "gt_first",
    )
    log.info("%s %s: %s", store.name, method, result.summary()["counts"])
    return result


def write_result(result: PoseResult, poses_path: str | Path, status_path: str | Path) -> None:
    """TUM trajectory plus a JSON side file: per-frame status, flag, correspondence and inlier counts."""
    write_tum_poses(poses_path, result.timestamps, result.poses)
    side = {**result.summary(), "frames_status": [s.to_dict() for s in result.statuses]}
    atomic_write_text(status_path, json.dumps(side, indent=1) + "\n")

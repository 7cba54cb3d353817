"""Projection unary (paper 1, III-B): keyframe labels -> 3D points -> frame k -> superpixel F(c).

Beyond the paper, a z-buffer keeps only the nearest point per pixel and a depth-consistency
test drops points that frame k's own depth says are hidden (occlusion='depth', the default);
occlusion='none' lets every projected point vote, as the paper does.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from labelprop.config.propagation import ProjectionConfig
from labelprop.geometry import Intrinsics, backproject, invert_rigid, project, transform_points, zbuffer
from labelprop.propagation.votes import superpixel_fractions

OCCLUSION = ("depth", "zbuffer", "none")


@dataclass
class LabelledCloud:
    """A keyframe's valid depth pixels in world coordinates with their annotated class (0 = unlabelled)."""

    frame_id: str
    points: np.ndarray  # (N, 3) float32, world frame
    labels: np.ndarray  # (N,) uint8


def keyframe_cloud(
    frame_id: str, depth_m: np.ndarray, labels: np.ndarray, pose: np.ndarray, intr: Intrinsics
) -> LabelledCloud:
    valid = depth_m > 0
    points = backproject(depth_m, intr)[valid]
    return LabelledCloud(frame_id, transform_points(pose.astype(np.float32), points), labels[valid].astype(np.uint8))


def project_votes(
    cloud: LabelledCloud, pose: np.ndarray, depth_m: np.ndarray, intr: Intrinsics, projection: ProjectionConfig
) -> tuple[np.ndarray, np.ndarray, bool]:
    """Pixels of frame k (flat indices) that receive a label from `cloud`, the labels, and
    whether a pixel may hold several votes (occlusion='none').

    Unlabelled keyframe points (label 0) still occlude but never vote.
    """
    mode = projection.occlusion
    if mode not in OCCLUSION:
        raise ValueError(f"projection.occlusion must be one of {OCCLUSION}, found {mode!r}")
    camera = transform_points(invert_rigid(pose).astype(np.float32), cloud.points)
    index, u, v, z = project(camera, intr)
    if mode == "none":
        keep = cloud.labels[index] > 0
        return (v[keep] * intr.width + u[keep]), cloud.labels[index[keep]], True
    nearest, winner = zbuffer(u, v, z, intr)
    pixels = np.flatnonzero(winner.ravel() >= 0)
    point = index[winner.ravel()[pixels]]
    labels = cloud.labels[point]
    keep = labels > 0
    if mode == "depth":
        measured = depth_m.ravel()[pixels]
        projected = nearest.ravel()[pixels]
        tolerance = projection.depth_tolerance_m + projection.depth_tolerance_rel * measured
        consistent = np.abs(projected - measured) <= tolerance
        if projection.accept_missing_depth:
            consistent |= measured <= 0
        keep &= consistent
    return pixels[keep], labels[keep], False


def votes_fractions(votes: tuple, segments: np.ndarray, n_classes: int) -> np.ndarray:
    """f_l(c) of paper 1 from one keyframe's `project_votes` result."""
    pixels, labels, multiple = votes
    return superpixel_fractions(segments, pixels, labels, n_classes, unique=multiple)


def keyframe_fractions(
    cloud: LabelledCloud,
    pose: np.ndarray,
    depth_m: np.ndarray,
    segments: np.ndarray,
    intr: Intrinsics,
    projection: ProjectionConfig,
    n_classes: int,
) -> np.ndarray:
    """f_l(c) of paper 1: per superpixel, the fraction of its pixels receiving class c from one keyframe."""
    return votes_fractions(project_votes(cloud, pose, depth_m, intr, projection), segments, n_classes)

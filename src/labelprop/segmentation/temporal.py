"""Temporal-consistency metrics of a segmented video: the property paper 2's segmentation is
for, which the space-time UE, accuracy and boundary recall of Table 1 do not isolate (per-frame
segments with fresh ids every frame score well on those).

  mean segment frames  mean over segment ids of the number of frames the id occurs in (at
                    least one pixel): Xu & Corso's "mean duration", the average temporal
                    length of supervoxels in their LIBSVX benchmark (a column name without
                    "duration", which would read as a timing); frames are counted, not
                    last - first + 1, so a segment that leaves and re-enters is not credited
                    with the gap
  switch fraction   of the pixels of frame t+1 that back-project onto a surface of frame t
                    (matching.back_projection: with depth, inside frame t, not occluded), the
                    fraction whose segment id differs from the id at their correspondence in
                    t, pooled over all consecutive pairs: how often a 3D point changes segment
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from labelprop.arrays import distinct
from labelprop.config.segmentation import MatchingConfig
from labelprop.geometry import Intrinsics, relative_pose
from labelprop.segmentation.matching import back_projection


def mean_segment_frames(labels: np.ndarray) -> float:
    """(N, H, W) segment ids -> mean number of frames a segment id occurs in (higher: longer-lived)."""
    ids = np.concatenate([distinct(frame) for frame in labels])
    return float(len(ids) / len(np.unique(ids)))


def correspondences(
    depths: Sequence[np.ndarray], poses: Sequence[np.ndarray], intr: Intrinsics, matching: MatchingConfig
) -> list[tuple[np.ndarray, np.ndarray]]:
    """Pixel correspondences (next_index, prev_index) of every consecutive frame pair t+1 -> t;
    they depend on depth and poses only, so one list serves every segmentation of a sequence.
    depths in metres, poses camera-to-world; `matching` (segmentation.matching) holds the depth
    range and occlusion tolerance."""
    return [
        back_projection(
            depths[t + 1],
            depths[t],
            relative_pose(poses[t + 1], poses[t]),
            intr,
            matching.min_depth_m,
            matching.max_depth_m,
            matching.occlusion_tolerance,
        )
        for t in range(len(depths) - 1)
    ]


def switch_fraction(labels: np.ndarray, pairs: list[tuple[np.ndarray, np.ndarray]]) -> float:
    """Fraction of corresponding 3D points whose segment id changes between consecutive frames
    (lower: more consistent); `pairs` from `correspondences`."""
    changed = total = 0
    for t, (next_index, prev_index) in enumerate(pairs):
        changed += int(np.count_nonzero(labels[t + 1].reshape(-1)[next_index] != labels[t].reshape(-1)[prev_index]))
        total += len(next_index)
    return changed / total if total else float("nan")


TEMPORAL_METRICS = ["mean_segment_frames", "switch_fraction"]


def temporal_scores(labels: np.ndarray, pairs: list[tuple[np.ndarray, np.ndarray]]) -> dict[str, float]:
    return {"mean_segment_frames": mean_segment_frames(labels), "switch_fraction": switch_fraction(labels, pairs)}

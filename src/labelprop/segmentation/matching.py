"""Graph matching of segments between consecutive frames through the 3D camera transform
(paper 2, sections 3.2 and 3.3).

Frame t+1 is back-projected into frame t with its depth and the relative pose; every pixel of
t+1 that lands on a visible surface of t links its independent segment s' to the consistent
segment s of t under it. Edge weights are overlap sizes, w_ij = |r_i ∩ r_j| (equation 1).
The best forward correspondence f(s) and reverse correspondence r(s') give the four cases:

  MATCHED   f(r(s')) = s' and r(f(s)) = s   s' keeps the id of r(s')
  NEW       r(s') = NULL or f(r(s')) != s'  s' gets a new id (no match, or part of a larger s)
  CARRIED   r(f(s)) != s                    s disappears from t+1's segmentation: it is carried
                                            into t+1 through the 3D transform, keeping its id
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from labelprop.geometry import Intrinsics, backproject, project, transform_points
from labelprop.segmentation.graph_segments import relabel_compact, scaled_min_size

NEW, MATCHED, CARRIED = 0, 1, 2
CASE_NAMES = {NEW: "new", MATCHED: "matched", CARRIED: "carried"}


def back_projection(
    depth_next: np.ndarray,
    depth_prev: np.ndarray,
    next_to_prev: np.ndarray,
    intr: Intrinsics,
    min_depth: float,
    max_depth: float,
    occlusion_tolerance: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Pixel correspondences t+1 -> t: flat indices (next_index, prev_index).

    A pixel of t+1 corresponds when it has depth, lands inside frame t, and (where t has depth)
    its depth there agrees with t's within `occlusion_tolerance` (else it is hidden in t).
    """
    valid = (depth_next >= min_depth) & (depth_next <= max_depth)
    next_index = np.flatnonzero(valid)
    points = backproject(depth_next, intr).reshape(-1, 3)[next_index]
    points = transform_points(next_to_prev, points)
    kept, u, v, z = project(points, intr)
    prev_index = v * intr.width + u
    seen = depth_prev.reshape(-1)[prev_index]
    measured = (seen >= min_depth) & (seen <= max_depth)
    visible = ~measured | (np.abs(z - seen) <= occlusion_tolerance * seen)
    return next_index[kept[visible]], prev_index[visible]


def overlap_matrix(prev_compact: np.ndarray, next_compact: np.ndarray, n_prev: int, n_next: int) -> np.ndarray:
    """w[i, j] = number of corresponding pixels between segment i of t and j of t+1 (equation 1)."""
    pairs = prev_compact.astype(np.int64) * n_next + next_compact
    return np.bincount(pairs, minlength=n_prev * n_next).reshape(n_prev, n_next)


def best_correspondences(weights: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(f, r): f[i] = best segment of t+1 for segment i of t, r[j] = best of t for j; -1 = NULL."""
    forward = (
        np.where(weights.max(axis=1) > 0, weights.argmax(axis=1), -1)
        if weights.shape[1]
        else np.full(weights.shape[0], -1)
    )
    reverse = (
        np.where(weights.max(axis=0) > 0, weights.argmax(axis=0), -1)
        if weights.shape[0]
        else np.full(weights.shape[1], -1)
    )
    return forward, reverse


@dataclass
class MatchResult:
    ids: np.ndarray  # (H, W) uint32 consistent segment ids of frame t+1
    segment_ids: np.ndarray  # ids present in frame t+1
    cases: np.ndarray  # NEW / MATCHED / CARRIED for each of segment_ids
    next_free_id: int


def match_segments(
    prev_ids: np.ndarray,
    next_labels: np.ndarray,
    next_index: np.ndarray,
    prev_index: np.ndarray,
    next_free_id: int,
    carry_disappearing: bool,
    min_carried_size: int,
) -> MatchResult:
    """Consistent ids for frame t+1 from t's ids, t+1's independent segments and correspondences.

    `min_carried_size` (pixels at 640x480; 0 keeps all) drops carried fragments too small to be more
    than registration noise at segment borders; their pixels keep the id of their own segment.
    """
    prev_compact, prev_values = relabel_compact(prev_ids)
    next_compact, _ = relabel_compact(next_labels)
    n_prev, n_next = len(prev_values), int(next_compact.max()) + 1
    weights = overlap_matrix(prev_compact.reshape(-1)[prev_index], next_compact.reshape(-1)[next_index], n_prev, n_next)
    forward, reverse = best_correspondences(weights)

    # Cases 1 and 2: each independent segment s' of t+1 keeps r(s')'s id or gets a new one.
    seg_id = np.zeros(n_next, dtype=np.int64)
    seg_case = np.full(n_next, NEW, dtype=np.int64)
    mutual = (reverse >= 0) & (forward[np.maximum(reverse, 0)] == np.arange(n_next))
    seg_id[mutual] = prev_values[reverse[mutual]]
    seg_case[mutual] = MATCHED
    fresh = np.flatnonzero(~mutual)
    seg_id[fresh] = next_free_id + np.arange(len(fresh))
    next_free_id += len(fresh)
    ids = seg_id[next_compact]
    case_map = seg_case[next_compact]

    # Case 3: a segment s of t with r(f(s)) != s vanished; its back-projected pixels keep its id.
    if carry_disappearing and len(next_index):
        vanished = np.ones(n_prev, dtype=bool)
        has_match = forward >= 0
        vanished[has_match] = reverse[forward[has_match]] != np.flatnonzero(has_match)
        linked_prev = prev_compact.reshape(-1)[prev_index]
        carried = vanished[linked_prev]
        if min_carried_size > 0:
            sizes = np.bincount(linked_prev[carried], minlength=n_prev)
            carried &= sizes[linked_prev] >= scaled_min_size(min_carried_size, prev_ids.shape)
        flat_ids, flat_case = ids.reshape(-1), case_map.reshape(-1)
        flat_ids[next_index[carried]] = prev_values[linked_prev[carried]]
        flat_case[next_index[carried]] = CARRIED

    present, first = np.unique(ids.reshape(-1), return_index=True)
    return MatchResult(ids.astype(np.uint32), present.astype(np.uint32), case_map.reshape(-1)[first], next_free_id)

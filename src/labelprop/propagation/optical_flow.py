"""Optical-flow baseline unary (paper 1, IV-A, eq. 4) and the frame-to-frame propagation order.

The flow vectors of superpixel s_j of frame k lead to the flowed region W_j in frame k-1: the
distinct pixels they land on. Every superpixel s_l of k-1 that W_j touches is a candidate, scored

    G(s_j, s_l) = phi(s_j, s_l) * IoU(W_j, s_l),    phi = 1 - chi2(HSV histograms)

and the candidate's labels receive that score, F_j(c) = sum_l G(s_j, s_l) f_l(c) with f_l(c) the
fraction of s_l's pixels labelled c in k-1 (`combine: sum`; `max` keeps the best candidate per
class instead). Pixels of s_j whose flow leaves the image count in |W_j| (content that k-1 does
not see), so such superpixels lose evidence instead of borrowing it. The Potts CRF then decides.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix

from labelprop.arrays import distinct
from labelprop.propagation.flow import flow_targets
from labelprop.propagation.histograms import chi2_similarity
from labelprop.propagation.keyframes import propagation_sources
from labelprop.propagation.votes import superpixel_fractions

COMBINE = ("sum", "max")


@dataclass
class Candidates:
    """Sparse (superpixel j of frame k, candidate l of frame k-1) pairs with IoU(W_j, s_l)."""

    current: np.ndarray  # (n_pairs,) superpixel ids in frame k
    previous: np.ndarray  # (n_pairs,) superpixel ids in frame k-1
    iou: np.ndarray  # (n_pairs,) float64


def flowed_candidates(segments: np.ndarray, segments_prev: np.ndarray, targets: np.ndarray) -> Candidates:
    """Candidates of every superpixel of frame k and the IoU of its flowed region with each.

    targets: flat pixel of k-1 per pixel of k (`flow.flow_targets`, -1 = leaves the image).
    """
    flat = segments.ravel().astype(np.int64)
    n_sp, n_prev, n_pix = int(flat.max()) + 1, int(segments_prev.max()) + 1, segments_prev.size
    inside = targets >= 0
    landed = distinct(flat[inside] * n_pix + targets[inside])  # W_j: distinct pixels, duplicates collapse
    j, t = landed // n_pix, landed % n_pix
    size_w = np.bincount(j, minlength=n_sp) + np.bincount(flat[~inside], minlength=n_sp)
    pair, inter = np.unique(j * n_prev + segments_prev.ravel()[t], return_counts=True)
    cur, prev = pair // n_prev, pair % n_prev
    size_prev = np.bincount(segments_prev.ravel(), minlength=n_prev)
    iou = inter / (size_w[cur] + size_prev[prev] - inter)
    return Candidates(cur, prev, iou.astype(np.float64))


def flow_scores(
    candidates: Candidates,
    hist: np.ndarray,
    hist_prev: np.ndarray,
    fractions_prev: np.ndarray,
    n_sp: int,
    combine: str = "sum",
) -> np.ndarray:
    """F (n_sp, n_classes) of frame k from scored candidates; fractions_prev: f_l(c) of frame k-1."""
    if combine not in COMBINE:
        raise ValueError(f"optical_flow.combine must be one of {COMBINE}, found {combine!r}")
    score = chi2_similarity(hist[candidates.current], hist_prev[candidates.previous]) * candidates.iou
    n_classes = fractions_prev.shape[1]
    if combine == "sum":
        weights = coo_matrix(
            (score, (candidates.current, candidates.previous)), shape=(n_sp, len(fractions_prev))
        ).tocsr()
        return np.asarray(weights @ fractions_prev)
    out = np.zeros((n_sp, n_classes))
    np.maximum.at(out, candidates.current, score[:, None] * fractions_prev[candidates.previous])
    return out


def transfer_scores(
    flow: np.ndarray,
    segments: np.ndarray,
    segments_prev: np.ndarray,
    labels_prev: np.ndarray,
    hist: np.ndarray,
    hist_prev: np.ndarray,
    n_classes: int,
    combine: str = "sum",
) -> np.ndarray:
    """Eq. 4 end to end: flow k -> k-1, superpixels of both frames, labels of k-1 -> F of frame k."""
    candidates = flowed_candidates(segments, segments_prev, flow_targets(flow))
    fractions = superpixel_fractions(segments_prev, np.arange(labels_prev.size), labels_prev.ravel(), n_classes)
    return flow_scores(candidates, hist, hist_prev, fractions, int(segments.max()) + 1, combine)


def flow_order(frame_ids: list[str], propagate: list[str], where=None) -> list[tuple[str, str, str]]:
    """(frame, frame it takes labels from, source keyframe) in an order where the source is ready.

    Each propagation keyframe feeds the frames after it up to the next keyframe (or the end),
    one step at a time; frames before the first keyframe are reached backwards from it (flow
    k -> k+1). Evaluation keyframes are targets like any other frame.
    """
    propagation_sources(frame_ids, propagate, where)  # same checks: known keyframes, at least one
    keyset = set(propagate)
    positions = [i for i, f in enumerate(frame_ids) if f in keyset]
    order = [(frame_ids[i], frame_ids[i + 1], frame_ids[positions[0]]) for i in range(positions[0] - 1, -1, -1)]
    for start, stop in zip(positions, positions[1:] + [len(frame_ids)]):
        order += [(frame_ids[i], frame_ids[i - 1], frame_ids[start]) for i in range(start + 1, stop)]
    return order

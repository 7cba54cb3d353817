"""Semantic transfer along the consistent segmentation (paper 2, equation 2):

    y_i(t+1) = y_i(t+1) + c * y_j(t)

for every segment i of frame t+1 whose id came from segment j = i of frame t. The sum is
renormalised to a distribution after each frame, so y(t) on the right is always a probability
vector and c alone sets how much of the history a frame keeps (the history then decays
geometrically with c / (1 + c) per frame).
"""

from __future__ import annotations

import numpy as np


def transfer_frame(
    ids: np.ndarray, scores: np.ndarray, prev_ids: np.ndarray, prev_scores: np.ndarray, inherited: np.ndarray, c: float
) -> np.ndarray:
    """Transferred scores (S, L) of one frame.

    ids (S,) sorted segment ids of frame t+1 with SVM scores (S, L); prev_ids (S',) sorted with
    the transferred scores of frame t; inherited: ids of frame t+1 that came from frame t.
    """
    out = scores.astype(np.float64, copy=True)
    if len(prev_ids) and len(inherited):
        carry = np.isin(ids, inherited) & np.isin(ids, prev_ids)
        rows = np.searchsorted(prev_ids, ids[carry])
        out[carry] += c * prev_scores[rows]
    total = out.sum(axis=1, keepdims=True)
    return (out / np.where(total > 0, total, 1.0)).astype(np.float32)


def transfer_sequence(
    frames: list[tuple[np.ndarray, np.ndarray]], inherited: list[np.ndarray], c: float
) -> list[np.ndarray]:
    """frames: per frame (sorted ids, SVM scores); inherited[k]: ids of frame k from frame k-1.
    Returns the transferred scores of every frame, in order."""
    out, prev_ids, prev = [], np.zeros(0, np.int64), np.zeros((0, 0), np.float32)
    for k, (ids, scores) in enumerate(frames):
        current = transfer_frame(ids, scores, prev_ids, prev, inherited[k] if k else np.zeros(0, np.int64), c)
        out.append(current)
        prev_ids, prev = ids, current
    return out

"""Which pixels of a propagated frame have keyframe evidence, so that no label is given without one.

Every method fills every pixel (the CRF or the superpixel pooling extends labels across the frame),
and far from the keyframes that fill is a guess that looks as confident as the rest: a frame that
one keyframe barely reaches came out one class everywhere. A pixel has evidence when a keyframe's
label lands within `reach_px` of it, or when its superpixel is covered by landed labels to at
least `min_superpixel_share`, so that one label in a corner of a wall-sized superpixel does not
vouch for the whole wall. Elsewhere a user gets 0 (`user_labels.unseen: unlabelled`) or the fill (`fill`).
"""

from __future__ import annotations

import cv2
import numpy as np

from labelprop.config.propagation import EvidenceConfig


def within_reach(reached: np.ndarray, reach_px: int) -> np.ndarray:
    """(H, W) bool: pixels within `reach_px` (a square window) of a True pixel of `reached`."""
    mask = np.ascontiguousarray(reached, dtype=np.uint8)
    if reach_px > 0:
        mask = cv2.dilate(mask, np.ones((2 * reach_px + 1, 2 * reach_px + 1), np.uint8))
    return mask.astype(bool)


def evidence_mask(reached: np.ndarray, segments: np.ndarray | None, evidence: EvidenceConfig) -> np.ndarray:
    """(H, W) bool: the pixels with keyframe evidence. reached: (H, W) bool, the pixels a keyframe
    label lands on; segments: the frame's superpixel ids, or None (no superpixel rule)."""
    mask = within_reach(reached, int(evidence.reach_px))
    if segments is None or not reached.any():
        return mask
    flat = segments.ravel()
    n_sp = int(flat.max()) + 1
    share = np.bincount(flat, weights=reached.ravel(), minlength=n_sp) / np.maximum(
        np.bincount(flat, minlength=n_sp), 1
    )
    covered = (share > 0) & (share >= float(evidence.min_superpixel_share))
    return mask | covered[segments]


def reached_pixels(votes: list, shape: tuple[int, int]) -> np.ndarray:
    """(H, W) bool: the pixels that any keyframe's `project_votes` result labels."""
    reached = np.zeros(shape[0] * shape[1], dtype=bool)
    for pixels, _labels, _several in votes:
        reached[np.asarray(pixels, np.int64)] = True
    return reached.reshape(shape)

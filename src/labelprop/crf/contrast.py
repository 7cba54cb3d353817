"""Contrast-sensitive Potts factors: cutting between similar colours costs more than along an edge.

w_pq = exp(-beta ||I_p - I_q||^2) in CIE-Lab, beta = 1 / (2 <||I_p - I_q||^2>) over the frame
(Boykov and Jolly 2001; Rother et al. 2004), one factor per 4-connected pair in `grid_pairs` order.

OpenCV's 8-bit Lab makes every squared difference an integer (at most 3 * 255^2), so they are
summed exactly in integers, plane by plane, and the exponential is taken once per distinct value
and looked up: the same factors to the bit as float arithmetic over the pixels, in about half the time.
"""

from __future__ import annotations

import cv2
import numpy as np


def squared_differences(color: np.ndarray) -> np.ndarray:
    """(n_pairs,) int32 ||Lab_p - Lab_q||^2 of every 4-connected pair (right pairs, then down pairs)."""
    lab = cv2.cvtColor(np.ascontiguousarray(color), cv2.COLOR_RGB2LAB)
    height, width = lab.shape[:2]
    right = np.zeros((height, max(width - 1, 0)), np.int32)
    down = np.zeros((max(height - 1, 0), width), np.int32)
    for channel in cv2.split(lab):
        plane = channel.astype(np.int32)
        across, along = plane[:, 1:] - plane[:, :-1], plane[1:] - plane[:-1]
        right += across * across
        down += along * along
    return np.concatenate([right.ravel(), down.ravel()])


def contrast_factors(color: np.ndarray) -> np.ndarray:
    """(n_pairs,) float64 factors in (0, 1] for an (H, W, 3) uint8 RGB frame."""
    squared = squared_differences(color)
    total = int(squared.sum(dtype=np.int64))
    if total <= 0:
        return np.ones(len(squared))
    mean = total / squared.size  # exact: the integer sum, correctly rounded once
    return np.exp(np.arange(int(squared.max()) + 1) / (-2.0 * mean))[squared]

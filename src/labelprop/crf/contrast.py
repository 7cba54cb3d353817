"""Contrast-sensitive Potts factors: cutting between similar colours costs more than along an edge.

w_pq = exp(-beta ||I_p - I_q||^2) in CIE-Lab, beta = 1 / (2 <||I_p - I_q||^2>) over the frame
(Boykov and Jolly 2001; Rother et al. 2004), one factor per 4-connected pair in `grid_pairs` order.
"""

from __future__ import annotations

import cv2
import numpy as np


def contrast_factors(color: np.ndarray) -> np.ndarray:
    """(n_pairs,) float64 factors in (0, 1] for an (H, W, 3) uint8 RGB frame."""
    lab = cv2.cvtColor(np.ascontiguousarray(color), cv2.COLOR_RGB2LAB).astype(np.float32)
    right = ((lab[:, 1:] - lab[:, :-1]) ** 2).sum(axis=-1).ravel()
    down = ((lab[1:] - lab[:-1]) ** 2).sum(axis=-1).ravel()
    squared = np.concatenate([right, down]).astype(np.float64)
    mean = float(squared.mean()) if squared.size else 0.0
    if mean <= 0:
        return np.ones_like(squared)
    return np.exp(-squared / (2.0 * mean))

"""HSV colour histograms of superpixels and their chi-squared distance (paper 1, eq. 4's phi)."""

from __future__ import annotations

import cv2
import numpy as np


def superpixel_histograms(rgb: np.ndarray, segments: np.ndarray, bins: list[int]) -> np.ndarray:
    """(n_superpixels, bh * bs * bv) joint HSV histograms, each normalised to sum 1.

    OpenCV's 8-bit HSV (H in 0..179, S and V in 0..255) is quantised into bins = [bh, bs, bv].
    """
    bh, bs, bv = (int(b) for b in bins)
    hsv = cv2.cvtColor(np.ascontiguousarray(rgb), cv2.COLOR_RGB2HSV).reshape(-1, 3).astype(np.int64)
    index = (hsv[:, 0] * bh // 180) * (bs * bv) + (hsv[:, 1] * bs // 256) * bv + hsv[:, 2] * bv // 256
    n_bins = bh * bs * bv
    flat = segments.ravel().astype(np.int64)
    n_sp = int(flat.max()) + 1
    counts = np.bincount(flat * n_bins + index, minlength=n_sp * n_bins).reshape(n_sp, n_bins).astype(np.float32)
    return counts / np.maximum(counts.sum(axis=1, keepdims=True), 1.0)


def chi2_distance(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """0.5 * sum (a - b)^2 / (a + b) over the last axis: 0 for equal, 1 for disjoint normalised histograms."""
    total = a + b
    diff = (a - b) ** 2
    return 0.5 * np.sum(np.divide(diff, total, out=np.zeros_like(diff), where=total > 0), axis=-1)


def chi2_similarity(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """phi = 1 - chi2 in [0, 1]: a similarity, so that alike superpixels give the larger unary score."""
    return 1.0 - chi2_distance(a, b)

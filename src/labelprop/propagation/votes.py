"""Superpixel label scores from per-pixel votes, shared by every propagation method.

Paper 1's F(c): per superpixel, the fraction of its pixels that receive label c from one
keyframe, averaged over the keyframes used. The unary of every pixel is -F of its superpixel.
"""

from __future__ import annotations

import numpy as np

from labelprop.arrays import distinct


def superpixel_fractions(
    segments: np.ndarray, pixels: np.ndarray, labels: np.ndarray, n_labels: int, unique: bool = False
) -> np.ndarray:
    """(n_superpixels, n_labels) fraction of each superpixel's pixels that received each label.

    pixels: flat pixel indices that received a vote, labels: the voted class per entry.
    unique=True first collapses repeated (pixel, label) votes (several points on one pixel).
    """
    flat = segments.ravel()
    n_sp = int(flat.max()) + 1
    pixels = np.asarray(pixels, dtype=np.int64)
    labels = np.asarray(labels, dtype=np.int64)
    if unique and len(pixels):
        pairs = distinct(pixels * n_labels + labels)
        pixels, labels = pairs // n_labels, pairs % n_labels
    size = np.bincount(flat, minlength=n_sp).astype(np.float64)
    counts = np.bincount(flat[pixels] * n_labels + labels, minlength=n_sp * n_labels).reshape(n_sp, n_labels)
    return counts / np.maximum(size, 1.0)[:, None]


def average_scores(scores: list[np.ndarray]) -> np.ndarray:
    """F(c): the mean of the per-keyframe fractions (one keyframe: its own)."""
    return np.mean(np.stack(scores), axis=0)


def weighted_average_scores(scores: list[np.ndarray], weights: list[float], counted: list[np.ndarray]) -> np.ndarray:
    """F(c) as a weighted mean: keyframe k adds weights[k] * its fractions, and counts in the
    denominator of the superpixels where counted[k] ((n_superpixels,) bool) holds; 0 where none
    counts (labelprop.propagation.every_keyframe)."""
    total = np.zeros_like(scores[0], dtype=np.float64)
    weight_sum = np.zeros(scores[0].shape[0], dtype=np.float64)
    for score, weight, where in zip(scores, weights, counted):
        total += float(weight) * score
        weight_sum += float(weight) * where
    return total / np.where(weight_sum > 0, weight_sum, 1.0)[:, None]

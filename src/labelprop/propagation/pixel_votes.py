"""Per-pixel label votes of the keyframes, before any pooling over superpixels.

V(p, c): the fraction of the keyframes that label pixel p that give it class c. Where the
keyframes' projected points reach a pixel they are right about 99 % of the time on the default
scenes; the superpixel pooling of paper 1 is what fills the pixels they miss.
"""

from __future__ import annotations

import numpy as np

from labelprop.arrays import distinct


def pixel_vote_fractions(votes: list[tuple], n_pixels: int, n_classes: int) -> np.ndarray:
    """(n_pixels, n_classes) float32 V from each keyframe's (flat pixels, labels, several) as
    `project_votes` returns them; where `several` (occlusion='none') a pixel one keyframe reaches
    with several points counts each class once for it."""
    counts = np.zeros(n_pixels * n_classes, dtype=np.float32)
    voters = np.zeros(n_pixels, dtype=np.float32)
    for pixels, labels, several in votes:
        pairs = np.asarray(pixels, np.int64) * n_classes + np.asarray(labels, np.int64)
        if several:
            pairs = distinct(pairs)
        counts += np.bincount(pairs, minlength=n_pixels * n_classes).astype(np.float32)
        voted = distinct(pairs // n_classes) if several else pairs // n_classes
        voters += np.bincount(voted, minlength=n_pixels).astype(np.float32)
    return counts.reshape(n_pixels, n_classes) / np.maximum(voters, 1.0)[:, None]


def winning_votes(fractions: np.ndarray, nearest: np.ndarray | None = None) -> np.ndarray:
    """(n_pixels,) class of the most votes, 0 where no keyframe votes; ties go to `nearest`
    ((n_pixels, n_classes) vote fractions of the nearest keyframe alone), then to the lower id."""
    score = fractions if nearest is None else fractions + 1e-3 * nearest
    labels = np.argmax(score, axis=1)
    labels[fractions.max(axis=1) <= 0] = 0
    return labels

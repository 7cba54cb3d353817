"""Per-pixel label votes of the keyframes, before any pooling over superpixels.

V(p, c): the fraction of the keyframes that label pixel p that give it class c. Where the
keyframes' projected points reach a pixel they are right about 99 % of the time on the default
scenes; the superpixel pooling of paper 1 is what fills the pixels they miss.
"""

from __future__ import annotations

import numpy as np

from labelprop.arrays import distinct


def pixel_vote_fractions(
    votes: list[tuple], n_pixels: int, n_classes: int, weights: list[float] | None = None
) -> np.ndarray:
    """(n_pixels, n_classes) float32 V from each keyframe's (flat pixels, labels, several) as
    `project_votes` returns them; where `several` (occlusion='none') a pixel one keyframe reaches
    with several points counts each class once for it. `weights`: one per keyframe (default 1),
    so V(p, c) is the weighted share of the keyframes reaching p that give it c."""
    # a keyframe's (pixel, class) pairs are distinct, so adding by fancy index counts each once,
    # and only the voted rows are divided (in place, by a mask rather than a gather of rows)
    counts = np.zeros(n_pixels * n_classes, dtype=np.float32)
    voters = np.zeros(n_pixels, dtype=np.float32)
    for i, (pixels, labels, several) in enumerate(votes):
        weight = np.float32(1.0 if weights is None else weights[i])
        pixels = np.asarray(pixels, np.int64)
        pairs = pixels * n_classes + np.asarray(labels, np.int64)
        if several:
            pairs = distinct(pairs)
        counts[pairs] += weight
        voters[distinct(pairs // n_classes) if several else pixels] += weight
    fractions = counts.reshape(n_pixels, n_classes)
    np.divide(fractions, voters[:, None], out=fractions, where=voters[:, None] > 0)
    return fractions


def winning_votes(fractions: np.ndarray, nearest: np.ndarray | None = None) -> np.ndarray:
    """(n_pixels,) class of the most votes, 0 where no keyframe votes; ties go to `nearest`
    ((n_pixels, n_classes) vote fractions of the nearest keyframe alone), then to the lower id."""
    score = fractions if nearest is None else fractions + 1e-3 * nearest
    labels = np.argmax(score, axis=1)
    labels[fractions.max(axis=1) <= 0] = 0
    return labels

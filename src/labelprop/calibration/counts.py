"""Right and wrong pixels per confidence value: the sufficient statistic of calibration.

A propagation output stores confidence as round(255 * F) (labelprop.io.propagated), so a
(256, 2) table of pixel counts, wrong in column 0 and right in column 1, holds everything a
reliability diagram, an expected calibration error or a monotone fit needs, for any number of
frames, in a few kilobytes. Pixels whose true class is 0 (unknown) are left out, as Table II
does; a pixel the method leaves at 0 counts as wrong.
"""

from __future__ import annotations

import numpy as np

from labelprop.io import FrameStore
from labelprop.io.propagated import PropagatedLabels

LEVELS = 256  # uint8 confidence values 0..255 = 0..1


def frame_counts(labels: np.ndarray, confidence: np.ndarray, truth: np.ndarray) -> np.ndarray:
    """(256, 2) int64 counts of one frame; confidence is in [0, 1] as PropagatedLabels reads it."""
    known = truth > 0
    level = np.clip(np.round(np.asarray(confidence)[known] * (LEVELS - 1)), 0, LEVELS - 1).astype(np.int64)
    right = (labels[known] == truth[known]).astype(np.int64)
    return np.bincount(level * 2 + right, minlength=2 * LEVELS).reshape(LEVELS, 2)


def run_counts(store: FrameStore, propagated: PropagatedLabels, frames) -> np.ndarray:
    """Counts of a propagation output on `frames`, against the store's annotations of them."""
    total = np.zeros((LEVELS, 2), np.int64)
    for frame_id in frames:
        total += frame_counts(propagated.labels(frame_id), propagated.confidence(frame_id), store.label(frame_id))
    return total

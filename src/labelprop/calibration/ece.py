"""Reliability diagram and expected calibration error (ECE) of confidence counts.

The confidence range [0, 1] is cut into `bins` equal bins; in each, the pixels' accuracy is set
against their mean confidence, and ECE is the pixel-weighted mean of the gaps (Guo et al.,
2017). `values` is the confidence each of the 256 levels stands for: level / 255 before
calibration, the fitted map after it (labelprop.calibration.fit), so both are measured alike.
"""

from __future__ import annotations

import numpy as np

from labelprop.calibration.counts import LEVELS

BINS = 10
RAW = np.arange(LEVELS) / (LEVELS - 1)  # what each uint8 level means before calibration


def reliability(counts: np.ndarray, values: np.ndarray = RAW, bins: int = BINS) -> dict[str, np.ndarray]:
    """Per bin: pixels, mean confidence and accuracy (nan where a bin is empty)."""
    counts = np.asarray(counts, np.float64)
    values = np.asarray(values, np.float64)
    which = np.minimum(np.floor(values * bins + 1e-9).astype(int), bins - 1)
    pixels = np.bincount(which, weights=counts.sum(axis=1), minlength=bins)
    right = np.bincount(which, weights=counts[:, 1], minlength=bins)
    confidence = np.bincount(which, weights=counts.sum(axis=1) * values, minlength=bins)
    with np.errstate(invalid="ignore", divide="ignore"):
        return {"pixels": pixels, "confidence": confidence / pixels, "accuracy": right / pixels}


def expected_calibration_error(counts: np.ndarray, values: np.ndarray = RAW, bins: int = BINS) -> float:
    """Sum over bins of (share of pixels) x |accuracy - mean confidence|, in [0, 1]; nan without pixels."""
    table = reliability(counts, values, bins)
    total = table["pixels"].sum()
    if total == 0:
        return float("nan")
    used = table["pixels"] > 0
    gaps = np.abs(table["accuracy"][used] - table["confidence"][used])
    return float(np.sum(table["pixels"][used] / total * gaps))

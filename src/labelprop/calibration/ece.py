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


def bin_sums(counts: np.ndarray, values: np.ndarray = RAW, bins: int = BINS) -> dict[str, np.ndarray]:
    """Per bin: pixels, right pixels and the sum of the pixels' confidence; sums, so those of
    several count tables (folds, frames) add up."""
    counts = np.asarray(counts, np.float64)
    values = np.asarray(values, np.float64)
    which = np.minimum(np.floor(values * bins + 1e-9).astype(int), bins - 1)
    pixels = np.bincount(which, weights=counts.sum(axis=1), minlength=bins)
    return {
        "pixels": pixels,
        "right": np.bincount(which, weights=counts[:, 1], minlength=bins),
        "confidence": np.bincount(which, weights=counts.sum(axis=1) * values, minlength=bins),
    }


def reliability(counts: np.ndarray, values: np.ndarray = RAW, bins: int = BINS) -> dict[str, np.ndarray]:
    """Per bin: pixels, mean confidence and accuracy (nan where a bin is empty)."""
    sums = bin_sums(counts, values, bins)
    with np.errstate(invalid="ignore", divide="ignore"):
        return {
            "pixels": sums["pixels"],
            "confidence": sums["confidence"] / sums["pixels"],
            "accuracy": sums["right"] / sums["pixels"],
        }


def expected_calibration_error(counts: np.ndarray, values: np.ndarray = RAW, bins: int = BINS) -> float:
    """Sum over bins of (share of pixels) x |accuracy - mean confidence|, in [0, 1]; nan without pixels."""
    return pooled_calibration_error([(counts, values)], bins)


def pooled_calibration_error(folds, bins: int = BINS) -> float:
    """The ECE of several count tables, each read with its own confidence values (`folds`: pairs
    of counts and values), their pixels pooled per bin: how a map fitted without each fold
    scores on it (leave one out). nan without pixels."""
    sums = [bin_sums(counts, values, bins) for counts, values in folds]
    if not sums:
        return float("nan")
    pooled = {key: sum(s[key] for s in sums) for key in sums[0]}
    total = pooled["pixels"].sum()
    if total == 0:
        return float("nan")
    with np.errstate(invalid="ignore", divide="ignore"):
        accuracy, confidence = pooled["right"] / pooled["pixels"], pooled["confidence"] / pooled["pixels"]
    used = pooled["pixels"] > 0
    gaps = np.abs(accuracy[used] - confidence[used])
    return float(np.sum(pooled["pixels"][used] / total * gaps))

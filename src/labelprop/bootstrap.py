"""Seeded bootstrap intervals for the result tables, so two runs print the same interval.

Two resampling units: frames of one sequence (their confusion matrices are summed, then scored,
as the table's own row is) and sequences (their scores are averaged, as a mean row is). Paired
intervals resample the same units for both sides of a difference.
"""

from __future__ import annotations

import numpy as np

from labelprop.metrics import batch_scores

DRAWS = 2000
SEED = 0
LEVEL = 95.0
METRICS = ("global", "average_per_class", "mean_iou")


def resampling_weights(n_items: int, draws: int = DRAWS, seed: int = SEED) -> np.ndarray:
    """(draws, n_items) how often each item appears in each resample (each row sums to n_items)."""
    rng = np.random.default_rng(seed)
    return rng.multinomial(n_items, np.full(n_items, 1.0 / n_items), size=draws).astype(np.float64)


def percentile_interval(samples: np.ndarray) -> tuple[float, float]:
    """The central LEVEL % of the finite bootstrap samples (NaN, NaN when there are none)."""
    samples = np.asarray(samples, dtype=np.float64)
    samples = samples[np.isfinite(samples)]
    if samples.size == 0:
        return float("nan"), float("nan")
    tail = (100.0 - LEVEL) / 2
    low, high = np.percentile(samples, [tail, 100.0 - tail])
    return float(low), float(high)


def frame_resampled_scores(confusions: np.ndarray, weights: np.ndarray) -> dict[str, np.ndarray]:
    """Metric samples (percent) of the summed confusion of each resample of frames.
    confusions: (n_frames, n, n); weights: (draws, n_frames) from `resampling_weights`."""
    n_frames, n, _ = confusions.shape
    summed = (weights @ confusions.reshape(n_frames, n * n).astype(np.float64)).reshape(-1, n, n)
    return {k: 100.0 * v for k, v in batch_scores(summed).items()}


def frame_intervals(confusions: np.ndarray, draws: int = DRAWS, seed: int = SEED) -> dict[str, tuple[float, float]]:
    """metric -> 95 % interval over frames of one sequence (NaN with fewer than 2 frames)."""
    confusions = np.asarray(confusions)
    if len(confusions) < 2:
        return {m: (float("nan"), float("nan")) for m in METRICS}
    samples = frame_resampled_scores(confusions, resampling_weights(len(confusions), draws, seed))
    return {m: percentile_interval(samples[m]) for m in METRICS}


def mean_interval(values: np.ndarray, draws: int = DRAWS, seed: int = SEED) -> tuple[float, float]:
    """95 % interval of the mean of `values` (one per sequence) over resampled sequences."""
    values = np.asarray(values, dtype=np.float64)
    values = values[np.isfinite(values)]
    if len(values) < 2:
        return float("nan"), float("nan")
    return percentile_interval(resampling_weights(len(values), draws, seed) @ values / len(values))


def verdict(low: float, high: float) -> str:
    """A difference holds when its whole interval lies above zero, fails when below."""
    if not (np.isfinite(low) and np.isfinite(high)):
        return "undecided"
    return "holds" if low > 0 else ("does not hold" if high < 0 else "undecided")

"""Seeded bootstrap intervals for the result tables, so two runs print the same interval.

The resampling unit is the frames of one sequence: their confusion matrices are summed, then
scored, as the table's own row is. Neighbouring frames of a video are alike, so resampling them
one by one as if independent gives intervals that are too narrow; a circular block bootstrap
(Politis and Romano, 1992) resamples contiguous stretches of `block` frames instead, and
`block=1` is the plain bootstrap (for evaluation frames far apart). Paired intervals resample
the same frames for both sides of a difference. Means over sequences use the t interval of
`labelprop.evaluation.paired`, not a bootstrap: with a handful of sequences a percentile
bootstrap's interval is too narrow.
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


def usable_block(n_items: int, block: int) -> int:
    """The block length a series of `n_items` can take: at most half the series, so a resample
    draws at least two blocks (one block of the whole series would resample nothing)."""
    return max(1, min(int(block), n_items // 2))


def block_weights(n_items: int, block: int = 1, draws: int = DRAWS, seed: int = SEED) -> np.ndarray:
    """(draws, n_items) item counts of a circular block bootstrap: each resample joins blocks of
    `usable_block` consecutive items, starting anywhere and wrapping past the end, cut to n_items.
    Every item has the same chance to be drawn, the ends included. Block 1: `resampling_weights`."""
    length = usable_block(n_items, block)
    if length == 1:
        return resampling_weights(n_items, draws, seed)
    n_blocks = -(-n_items // length)
    starts = np.random.default_rng(seed).integers(0, n_items, size=(draws, n_blocks))
    items = ((starts[:, :, None] + np.arange(length)) % n_items).reshape(draws, -1)[:, :n_items]
    offsets = (items + n_items * np.arange(draws)[:, None]).ravel()
    return np.bincount(offsets, minlength=draws * n_items).reshape(draws, n_items).astype(np.float64)


def percentile_interval(samples: np.ndarray) -> tuple[float, float]:
    """The central LEVEL % of the finite bootstrap samples (NaN, NaN when there are none)."""
    samples = np.asarray(samples, dtype=np.float64)
    samples = samples[np.isfinite(samples)]
    if samples.size == 0:
        return float("nan"), float("nan")
    tail = (100.0 - LEVEL) / 2
    low, high = np.percentile(samples, [tail, 100.0 - tail])
    return float(low), float(high)


def bootstrap_p(samples: np.ndarray) -> float:
    """Two-sided p-value of a difference's bootstrap samples against zero: twice the smaller
    share of samples on either side of zero, so p < 1 - LEVEL / 100 about when the percentile
    interval excludes zero. Each share counts the observed difference as one more sample
    ((k + 1) / (draws + 1)), so p is never 0: 2000 draws resolve p down to 0.001 (NaN without
    finite samples)."""
    samples = np.asarray(samples, dtype=np.float64)
    samples = samples[np.isfinite(samples)]
    if samples.size == 0:
        return float("nan")
    side = min(np.sum(samples <= 0), np.sum(samples >= 0))
    return float(min(1.0, 2.0 * (side + 1) / (samples.size + 1)))


def frame_resampled_scores(confusions: np.ndarray, weights: np.ndarray) -> dict[str, np.ndarray]:
    """Metric samples (percent) of the summed confusion of each resample of frames.
    confusions: (n_frames, n, n); weights: (draws, n_frames) from `block_weights`."""
    n_frames, n, _ = confusions.shape
    summed = (weights @ confusions.reshape(n_frames, n * n).astype(np.float64)).reshape(-1, n, n)
    return {k: 100.0 * v for k, v in batch_scores(summed).items()}


def frame_intervals(
    confusions: np.ndarray, block: int = 1, draws: int = DRAWS, seed: int = SEED
) -> dict[str, tuple[float, float]]:
    """metric -> 95 % interval over the frames of one sequence, in blocks of `block` consecutive
    frames (NaN with fewer than 2 frames)."""
    confusions = np.asarray(confusions)
    if len(confusions) < 2:
        return {m: (float("nan"), float("nan")) for m in METRICS}
    samples = frame_resampled_scores(confusions, block_weights(len(confusions), block, draws, seed))
    return {m: percentile_interval(samples[m]) for m in METRICS}

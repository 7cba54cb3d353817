"""Paired comparison of two methods measured on the same units (seeds, here): the mean gain, its
95 % interval and a two-sided paired t-test.

Why the t-test and not Wilcoxon's signed-rank test: with five seeds the smallest two-sided p-value
the exact signed-rank test can give is 2 / 2^5 = 0.0625, so no claim could ever hold at
p < 0.05; the t-test's interval and p-value agree with each other (the interval excludes 0
exactly when p < 0.05), and both are stated as the paired t-test's.
"""

from __future__ import annotations

import numpy as np
from scipy import stats

LEVEL = 0.95
ALPHA = 1.0 - LEVEL
# Gains that are all equal have no spread to test against; with fewer units than this, equal
# gains say more about how coarse the measurement is than about an effect, so they decide nothing.
MIN_UNITS_WITHOUT_SPREAD = 5
TEST_NAME = "paired t-test (two-sided)"


def paired_t(better: np.ndarray, worse: np.ndarray) -> dict:
    """Gains better - worse, paired by position: n, mean gain, their sample standard deviation
    `sd`, the t-distribution's 95 % interval of the mean, t and the two-sided p-value (NaN with
    fewer than 2 pairs). Gains that are all
    equal have no spread: p is 1 when they are zero; when they are not, p is 0 from
    MIN_UNITS_WITHOUT_SPREAD pairs on and NaN (undecided) below."""
    gains = np.asarray(better, dtype=np.float64) - np.asarray(worse, dtype=np.float64)
    gains = gains[np.isfinite(gains)]
    n = len(gains)
    out = {"n": n, "mean_gain": float(gains.mean()) if n else float("nan")}
    if n < 2:
        nan = float("nan")
        return {**out, "sd": nan, "ci_low": nan, "ci_high": nan, "t": nan, "p_value": nan}
    sd = float(gains.std(ddof=1))
    out["sd"] = sd
    if sd == 0.0:
        mean = out["mean_gain"]
        return {
            **out,
            "ci_low": mean,
            "ci_high": mean,
            "t": float("nan") if mean == 0 else float(np.sign(mean) * np.inf),
            "p_value": 1.0 if mean == 0 else (0.0 if n >= MIN_UNITS_WITHOUT_SPREAD else float("nan")),
        }
    se = sd / np.sqrt(n)
    half = float(stats.t.ppf(1.0 - ALPHA / 2, n - 1)) * se
    t = out["mean_gain"] / se
    p = float(2.0 * stats.t.sf(abs(t), n - 1))
    return {**out, "ci_low": out["mean_gain"] - half, "ci_high": out["mean_gain"] + half, "t": float(t), "p_value": p}


def mean_interval(values) -> tuple[float, float, float]:
    """(mean, ci_low, ci_high): the values' mean and its 95 % t-interval (the test of the values
    against zero)."""
    values = np.asarray(values, dtype=np.float64)
    interval = paired_t(values, np.zeros_like(values))
    return float(values.mean()), interval["ci_low"], interval["ci_high"]


def p_text(p_value: float, spec: str = ".3f") -> str:
    """'p = 0.355' for a tested gain; a gain without a p-value (fewer than 2 units, or equal gains
    on too few) says so instead of printing nan."""
    if np.isfinite(p_value):
        return f"p = {p_value:{spec}}"
    return "no p-value (too few units, or equal gains on too few to test)"


def claim_verdict(mean_gain: float, p_value: float) -> str:
    """holds: the gain is positive at p < 0.05; does not hold: it is negative at p < 0.05;
    undecided otherwise (the data cannot tell)."""
    if not np.isfinite(p_value) or p_value >= ALPHA:
        return "undecided"
    return "holds" if mean_gain > 0 else "does not hold"

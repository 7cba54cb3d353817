"""The smallest gain a run could detect, so an undecided claim says whether the run was too small.

For a paired t-test of n gains with standard deviation sd at two-sided level alpha, the
smallest mean gain detected with probability `POWER` solves, for the noncentrality
delta = gain * sqrt(n) / sd, P(|T| > t_{1-alpha/2, n-1}) = POWER with T noncentral t on n - 1
degrees of freedom (solved exactly; close to (t_{1-alpha/2, n-1} + t_{POWER, n-1}) sd / sqrt(n)).
A difference measured by the bootstrap of one sequence uses the normal form
(z_{1-alpha/2} + z_{POWER}) times its bootstrap standard error. The spread is the run's own,
observed: the answer is an estimate, as good as that spread.

An undecided claim can still be decided against the paper's size: where the interval of the gain
at the family's strictest level (alpha / m, the level of the detectable gain) leaves out the
paper's own gain, the run rules the paper's effect out even though it cannot tell the gain from 0.
"""

from __future__ import annotations

import numpy as np
from scipy import optimize, stats

from labelprop.evaluation.paired import MIN_UNITS_WITHOUT_SPREAD

POWER = 0.8
TOO_SMALL = "run too small to test the paper's effect"
RULED_OUT = "the paper's effect ruled out"


def t_power(gain: float, sd: float, n: int, alpha: float) -> float:
    """Chance that a two-sided paired t-test of n gains (spread sd) at level alpha rejects
    when the true mean gain is `gain`."""
    df = n - 1
    critical = stats.t.ppf(1.0 - alpha / 2, df)
    delta = gain * np.sqrt(n) / sd
    # P(T < -c | delta) = P(T > c | -delta); scipy returns NaN for a tail too far out to matter
    tails = np.nan_to_num([stats.nct.sf(critical, df, delta), stats.nct.sf(critical, df, -delta)], nan=0.0)
    return float(min(1.0, tails.sum()))


def detectable_gain_t(sd: float, n: int, alpha: float, power: float = POWER) -> float:
    """Smallest mean gain a paired t-test of n gains with spread sd detects with `power` at
    two-sided level alpha (points, like sd). NaN with fewer than 2 gains or no spread on fewer
    than MIN_UNITS_WITHOUT_SPREAD (equal gains there decide nothing); 0 for equal gains on more,
    which the test takes as exact."""
    if n < 2 or not np.isfinite(sd):
        return float("nan")
    if sd == 0.0:
        return 0.0 if n >= MIN_UNITS_WITHOUT_SPREAD else float("nan")
    scale = sd / np.sqrt(n)
    high = (stats.t.ppf(1.0 - alpha / 2, n - 1) + stats.norm.ppf(power) + 10.0) * scale
    while t_power(high, sd, n, alpha) < power:
        high *= 2.0
    return float(optimize.brentq(lambda gain: t_power(gain, sd, n, alpha) - power, 0.0, high, xtol=1e-10))


def detectable_gain_normal(standard_error: float, alpha: float, power: float = POWER) -> float:
    """Smallest gain a two-sided normal test at level alpha detects with `power`, given the
    estimate's standard error (a bootstrap's): (z_{1-alpha/2} + z_power) * standard_error."""
    if not np.isfinite(standard_error):
        return float("nan")
    return float((stats.norm.ppf(1.0 - alpha / 2) + stats.norm.ppf(power)) * standard_error)


def family_interval(
    gain: float, sd: float, n: int, alpha: float, standard_error: float = float("nan")
) -> tuple[float, float]:
    """Two-sided interval of the mean gain at level alpha (the family's, alpha / m): t on n - 1
    degrees of freedom from the gains' spread, or normal from a bootstrap's standard error.
    (NaN, NaN) without a spread to build it from."""
    if np.isfinite(standard_error):
        half = stats.norm.ppf(1.0 - alpha / 2) * standard_error
    elif n >= 2 and np.isfinite(sd) and sd > 0:
        half = stats.t.ppf(1.0 - alpha / 2, n - 1) * sd / np.sqrt(n)
    else:
        return float("nan"), float("nan")
    return float(gain - half), float(gain + half)


def with_power(
    verdict: str, paper_gain: float, detectable: float, interval: tuple[float, float] = (np.nan, np.nan)
) -> str:
    """An undecided verdict says why where it can: the paper's own gain lies outside the gain's
    interval at the family's level (`family_interval`), so the paper's effect is ruled out; or
    it is below what the run could detect, so the run did not test it. Every other verdict is kept."""
    if verdict != "undecided" or not np.isfinite(paper_gain):
        return verdict
    low, high = interval
    if (paper_gain > 0 and high < paper_gain) or (paper_gain < 0 and low > paper_gain):
        return RULED_OUT
    if np.isfinite(detectable) and abs(paper_gain) < detectable:
        return TOO_SMALL
    return verdict

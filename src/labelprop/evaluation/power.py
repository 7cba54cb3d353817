"""The smallest gain a run could detect, so an undecided claim says whether the run was too small.

For a paired t-test of n gains with standard deviation sd at two-sided level alpha, the
smallest mean gain detected with probability `POWER` solves, for the noncentrality
delta = gain * sqrt(n) / sd, P(|T| > t_{1-alpha/2, n-1}) = POWER with T noncentral t on n - 1
degrees of freedom (solved exactly; close to (t_{1-alpha/2, n-1} + t_{POWER, n-1}) sd / sqrt(n)).
A difference measured by the bootstrap of one sequence uses the normal form
(z_{1-alpha/2} + z_{POWER}) times its bootstrap standard error. The spread is the run's own,
observed: the answer is an estimate, as good as that spread.
"""

from __future__ import annotations

import numpy as np
from scipy import optimize, stats

from labelprop.evaluation.paired import MIN_UNITS_WITHOUT_SPREAD

POWER = 0.8
TOO_SMALL = "run too small to test the paper's effect"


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


def with_power(verdict: str, paper_gain: float, detectable: float) -> str:
    """An undecided verdict where the paper's own gain is below what the run could detect says
    so: the run did not test the paper's effect. Every other verdict is kept."""
    if verdict == "undecided" and np.isfinite(paper_gain) and np.isfinite(detectable) and abs(paper_gain) < detectable:
        return TOO_SMALL
    return verdict

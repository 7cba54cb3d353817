"""A table's family of claims: each claim and metric tested, Holm's correction over all of them,
and beside each the smallest gain the run could detect, so a reader sees the verdict before and
after the correction and whether an undecided claim was testable at all.

Every table of claims (Table II, Table III, paper 2's Table 3 and its ablation) adds the same
columns, named here, to its tests: `family_tests` (the m of the correction), `p_holm`,
`verdict_holm`, `detectable_gain` (80 % power at 0.05 / m, Holm's strictest level, so a gain
this large is detected wherever its p ranks) and `reading` (the corrected verdict; an undecided
one reads "the paper's effect ruled out" where the gain's interval at 0.05 / m leaves out the
paper's gain, or "run too small to test the paper's effect" where the paper's gain is below the
detectable one).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from labelprop.evaluation.multiple_testing import CORRECTION, holm_by_hypothesis
from labelprop.evaluation.paired import ALPHA, claim_verdict, p_text
from labelprop.evaluation.power import POWER, detectable_gain_normal, detectable_gain_t, family_interval, with_power

FAMILY_PREFIX = "Family of claims"
"""How a reading page's family sentence starts (the front page copies the line that does)."""
COLUMNS = ("family_tests", "p_holm", "verdict_holm", "detectable_gain", "reading")


def family_columns(
    tests: pd.DataFrame, gain: str = "mean_gain", units: str = "n", hypotheses=None, members=None
) -> pd.DataFrame:
    """`tests` with COLUMNS added. tests: one row per claim and metric with `gain`, `p_value`,
    `sd` and `units` (the paired t-test's), optionally `standard_error` (a bootstrap's: it takes
    the normal form of the detectable gain) and `paper_gain`. hypotheses: a key per row, equal
    for rows that test the same models on the same metric (counted once); members: a boolean per
    row, False for rows reported but outside the family (they get no corrected columns)."""
    out = tests.copy()
    members = np.ones(len(out), bool) if members is None else np.asarray(members, bool)
    keys = list(range(len(out))) if hypotheses is None else list(hypotheses)
    inside = np.flatnonzero(members)
    adjusted, m = holm_by_hypothesis(out["p_value"].to_numpy()[inside], [keys[k] for k in inside])
    alpha = ALPHA / max(m, 1)
    paper = out["paper_gain"] if "paper_gain" in out else pd.Series(np.nan, index=out.index)
    errors = out["standard_error"] if "standard_error" in out else pd.Series(np.nan, index=out.index)
    columns = {c: [None] * len(out) for c in COLUMNS}
    for k, index in enumerate(inside):
        row = out.iloc[index]
        error = float(errors.iloc[index])
        if np.isfinite(error):
            detectable = detectable_gain_normal(error, alpha)
        else:
            detectable = detectable_gain_t(float(row["sd"]), int(row[units]), alpha)
        interval = family_interval(float(row[gain]), float(row["sd"]), int(row[units]), alpha, error)
        holm_verdict = claim_verdict(float(row[gain]), float(adjusted[k]))
        columns["family_tests"][index] = m
        columns["p_holm"][index] = float(adjusted[k])
        columns["verdict_holm"][index] = holm_verdict
        columns["detectable_gain"][index] = detectable
        columns["reading"][index] = with_power(holm_verdict, _number(paper.iloc[index]), detectable, interval)
    for name in COLUMNS:
        out[name] = pd.array(columns[name], dtype="Int64" if name == "family_tests" else None)
    for name in ("p_holm", "detectable_gain"):
        out[name] = out[name].astype("float64")
    return out


def _number(value) -> float:
    return float("nan") if value is None or pd.isna(value) else float(value)


def counted(n: int, noun: str) -> str:
    """'1 claim', '6 claims'."""
    return f"{n} {noun}{'' if n == 1 else 's'}"


def family_sentence(tests: pd.DataFrame, what: str, primary: str | None = None) -> str:
    """The reading's sentence declaring the family: its size, what it is made of, the
    correction, the primary metric, and how the detectable gain is worked out."""
    sizes = tests["family_tests"].dropna()
    m = int(sizes.iloc[0]) if len(sizes) else 0
    level = ALPHA / max(m, 1)
    primary_text = f"; primary metric: {primary}" if primary else ""
    return (
        f"{FAMILY_PREFIX}: {m} tests ({what}), {CORRECTION}'s correction at {100 * ALPHA:g} % over all of them"
        f"{primary_text}. Each claim gives its p before the correction and {CORRECTION}'s adjusted p; "
        f"detectable: the smallest gain the run detects with {100 * POWER:g} % power at {ALPHA:g} / {m} = {level:.2g}, "
        "from its observed spread."
    )


def gain_text(row, gain: str = "mean_gain", name: str = "", unit: str = "") -> str:
    """One test of the family in words: gain, 95 % interval, p before and after the correction,
    the detectable gain and the paper's own gain where it has one."""
    detectable = f"{row['detectable_gain']:.1f}" if pd.notna(row["detectable_gain"]) else "none (too few units)"
    paper = f", paper {row['paper_gain']:+.1f}" if "paper_gain" in row and pd.notna(row["paper_gain"]) else ""
    holm = f"{CORRECTION} p = {row['p_holm']:.2g}" if pd.notna(row["p_holm"]) else f"no {CORRECTION} p"
    return (
        f"{name + ' ' if name else ''}{row[gain]:+.1f}{unit} [{row['ci_low']:+.1f}, {row['ci_high']:+.1f}] "
        f"({p_text(row['p_value'], '.2g')}, {holm}; detectable {detectable}{paper})"
    )


def verdict_phrase(rows: pd.DataFrame, names: dict[str, str], primary: str) -> str:
    """A claim's verdict from its rows (indexed by metric): the primary metric's reading after the
    correction in bold, then its uncorrected verdict and every other metric's, in `names` order."""
    present = [m for m in [primary, *(m for m in names if m != primary)] if m in rows.index]
    head = rows.loc[present[0]]
    text = (
        f"**{head['reading']}** ({names[present[0]]}{', the primary metric' if present[0] == primary else ''}, "
        f"after {CORRECTION}'s correction; uncorrected: {head['verdict']}"
    )
    for metric in present[1:]:
        text += f"; {names[metric]}: {rows.loc[metric, 'reading']}, uncorrected: {rows.loc[metric, 'verdict']}"
    return text + ")"

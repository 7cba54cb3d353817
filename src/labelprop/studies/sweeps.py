"""Parameter sweeps of the propagation: which runs a sweep needs, and the summary table.

A sweep point is a propagation variant (the swept value is spelled into the output path, see
`labelprop.propagation.variant`), so every point is cached on its own and editing the value
list re-runs only the new points. Sweeps are generic over the Table II methods: each method's
default variant gets the swept value written into it.
"""

from __future__ import annotations

import pandas as pd

from labelprop.evaluation.multiple_testing import holm
from labelprop.propagation.table2_runs import default_runs
from labelprop.propagation.variant import PATTERNS, method_of, parse, rewritten, with_potts, with_split_ratio

PARAMETERS = {
    "potts": "Potts weight b",
    "split_ratio": "split ratio (fraction of keyframes that propagate)",
}
SUMMARY_METRICS = ("global", "average_per_class", "mean_iou")
GAIN_METRIC = "mean_iou"  # the primary metric, as in Table II's family
# where each parameter's default lives in the composed configuration
DEFAULT_KEYS = {"potts": ("crf", "potts"), "split_ratio": ("split", "ratio")}


def default_value(config: dict, parameter: str, method: str | None = None) -> float:
    """The value a run of `method` takes of a swept parameter when nothing sweeps it. The Potts
    weight is the one its default variant spells (Table II's rows: optical flow's own weight,
    none for the pixel votes); otherwise, and without a method, the configuration's."""
    if parameter == "potts" and method is not None:
        variant = default_runs(config).rows.get(method)
        if variant is not None and method_of(variant) in PATTERNS:
            fields = parse(method_of(variant), variant)
            if "potts" in fields:
                return float(fields["potts"])
    group, key = DEFAULT_KEYS[parameter]
    return float(config[group][key])


def default_values(config: dict, parameter: str, methods) -> dict[str, float]:
    """method -> its default value of the swept parameter (`default_value`)."""
    return {method: default_value(config, parameter, method) for method in dict.fromkeys(methods)}


def defaults_text(defaults: dict[str, float], parameter: str) -> str:
    """'potts = 2.5; optical_flow: 1': the value most methods take, then each method's own."""
    values = list(defaults.values())
    common = max(dict.fromkeys(values), key=values.count)
    own = [f"{method}: {value:g}" for method, value in defaults.items() if value != common]
    return "; ".join([f"{parameter} = {common:g}", *own])


def sweep_runs(
    runs: dict[str, str],
    parameter: str,
    values: list[float],
    methods: list[str] | None = None,
    split_ratio: float | None = None,
) -> list[dict]:
    """One {method, variant, value} per method of `runs` (method -> default variant) and value.

    A split ratio equal to `split_ratio` (split.ratio) is the method's default run itself,
    so the sweep reuses it instead of computing it twice."""
    if parameter not in PARAMETERS:
        raise ValueError(f"unknown sweep parameter {parameter!r}; known: {sorted(PARAMETERS)}")
    unknown = sorted(set(methods or []) - set(runs))
    if unknown:
        raise ValueError(
            f"experiment.sweeps.methods names {unknown}, "
            f"which are not propagation methods of this workflow {sorted(runs)}"
        )
    if len(set(values)) != len(values):
        raise ValueError(f"sweep values of {parameter} repeat: {values}")
    chosen = [m for m in runs if not methods or m in methods]
    out = []
    for method in chosen:
        for value in values:
            if parameter == "potts":
                variant = with_potts(runs[method], float(value))
            else:
                variant = with_split_ratio(runs[method], float(value), split_ratio)
            out.append({"method": method, "variant": variant, "value": float(value)})
    return out


def grid_variants(base: str, grid: dict) -> list[str]:
    """`base` rewritten to every superpixels x occlusion x potts of `grid` (experiment.sweeps.grid:
    the propagation_sweep target), in that nesting order."""
    return [
        rewritten(base, superpixels=sp, occlusion=occ, potts=float(potts))
        for sp in grid["superpixels"]
        for occ in grid["occlusion"]
        for potts in grid["potts"]
    ]


def sweep_summary(
    table: pd.DataFrame,
    values: dict[tuple[str, str], float],
    parameter: str,
    default: dict[str, float] | float | None = None,
    metric: str = GAIN_METRIC,
) -> pd.DataFrame:
    """Sequence-mean rows of a Table II-style table (labelprop.evaluation.table2.propagation_table),
    one per (protocol, method, value), sorted by value; `values` maps (method, variant) -> value.

    Given the `default` value (the configuration's; a dict: each method's), each row also gets its gain in `metric` over
    the default's run of the same method and protocol, paired by sequence: the mean gain, its
    95 % t interval, the paired t-test's p and Holm's correction over the other values of that
    method and protocol (their family), with the verdict "beats the default" after it."""
    means = table[table["sequence"] == "mean"].copy()
    means.insert(0, parameter, [values[(m, v)] for m, v in zip(means["method"], means["variant"])])
    keep = ["protocol", "method", parameter, *SUMMARY_METRICS, "variant"]
    summary = means[keep].sort_values(["protocol", "method", parameter], kind="stable").reset_index(drop=True)
    for name in SUMMARY_METRICS:
        summary[name] = summary[name].astype(float)
    if default is None:
        return summary
    gains = gains_over_default(table, values, default, metric)
    return summary.merge(gains, on=["protocol", "method", "variant"], how="left", validate="one_to_one")


def gains_over_default(
    table: pd.DataFrame, values: dict, default: dict[str, float] | float, metric: str = GAIN_METRIC
) -> pd.DataFrame:
    """Per (protocol, method, variant) of a swept value other than the method's `default` (one
    value for every method, or method -> value): the paired gain in
    `metric` over the default's run across the sequences (gain, gain_ci_low, gain_ci_high,
    p_value), p_holm and verdict_holm over the values of the same method and protocol."""
    from labelprop.evaluation.paired import claim_verdict, paired_t  # SciPy: the table job's, not planning's

    rows = table[table["sequence"] != "mean"].copy()
    rows["value"] = [values[(m, v)] for m, v in zip(rows["method"], rows["variant"])]
    out = []
    for (protocol, method), group in rows.groupby(["protocol", "method"], sort=True):
        own = default[method] if isinstance(default, dict) else default
        base = group[group["value"] == own].set_index("sequence")[metric].astype(float)
        family = []
        for variant, runs in group[group["value"] != own].groupby("variant", sort=False):
            runs = runs.set_index("sequence")[metric].astype(float)
            shared = [s for s in runs.index if s in base.index]
            # no shared sequence (the default was not swept) gives paired_t's NaNs
            test = paired_t(runs[shared].to_numpy(), base[shared].to_numpy())
            family.append(
                {
                    "protocol": protocol,
                    "method": method,
                    "variant": variant,
                    "gain": test["mean_gain"],
                    "gain_ci_low": test["ci_low"],
                    "gain_ci_high": test["ci_high"],
                    "p_value": test["p_value"],
                }
            )
        adjusted = holm([row["p_value"] for row in family])
        for row, p in zip(family, adjusted):
            out.append({**row, "p_holm": p, "verdict_holm": claim_verdict(row["gain"], p)})
    gain_columns = ["gain", "gain_ci_low", "gain_ci_high", "p_value", "p_holm", "verdict_holm"]
    return pd.DataFrame(out, columns=["protocol", "method", "variant", *gain_columns])

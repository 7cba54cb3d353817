"""Parameter sweeps of the propagation: which runs a sweep needs, and the summary table.

A sweep point is a propagation variant (the swept value is spelled into the output path, see
`labelprop.propagation.variant`), so every point is cached on its own and editing the value
list re-runs only the new points. Sweeps are generic over the Table II methods: each method's
default variant gets the swept value written into it.
"""

from __future__ import annotations

import pandas as pd

from labelprop.propagation.variant import rewritten, with_potts, with_split_ratio

PARAMETERS = {
    "potts": "Potts weight b",
    "split_ratio": "split ratio (fraction of keyframes that propagate)",
}
SUMMARY_METRICS = ("global", "average_per_class", "mean_iou")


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


def sweep_summary(table: pd.DataFrame, values: dict[tuple[str, str], float], parameter: str) -> pd.DataFrame:
    """Sequence-mean rows of a Table II-style table (labelprop.evaluation.table2.propagation_table),
    one per (protocol, method, value), sorted by value; `values` maps (method, variant) -> value."""
    means = table[table["sequence"] == "mean"].copy()
    means.insert(0, parameter, [values[(m, v)] for m, v in zip(means["method"], means["variant"])])
    keep = ["protocol", "method", parameter, *SUMMARY_METRICS, "variant"]
    summary = means[keep].sort_values(["protocol", "method", parameter], kind="stable").reset_index(drop=True)
    for metric in SUMMARY_METRICS:
        summary[metric] = summary[metric].astype(float)
    return summary

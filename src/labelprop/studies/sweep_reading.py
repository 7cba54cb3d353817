"""What the development split's sweeps say of the defaults: for each swept parameter, method and
protocol, every value's mean IoU and its gain over the default's run, and whether any value beats
the default after Holm's correction (the sweep tables' columns, labelprop.studies.sweeps).

    python -m labelprop.studies.sweep_reading [--results results_dev] [--out build/sweeps.md]

The defaults were fixed before these sweeps scored anything; the reading says whether the
development split asks to move one, and by how much the best value leads, interval included.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import pandas as pd

from labelprop.config.compose import compose_config
from labelprop.propagation.table2_runs import OURS
from labelprop.reporting.docs_block import emit_section
from labelprop.reporting.summary import git_state
from labelprop.studies.sweeps import PARAMETERS, default_values, defaults_text

REPO = Path(__file__).resolve().parents[3]
EXPERIMENTS = {"potts": "sweep_potts", "split_ratio": "sweep_keyframes"}


def parameter_reading(summary: pd.DataFrame, parameter: str, defaults: dict[str, float]) -> list[str]:
    """Markdown lines of one sweep table: a row per (method, protocol, value), then the verdict
    on the method's default for each method and protocol. defaults: method -> its default value
    (`labelprop.studies.sweeps.default_values`)."""
    label = PARAMETERS[parameter]
    lines = [
        f"**{label}** (default {defaults_text(defaults, parameter)}; `make reproduce-sweeps`, "
        f"experiment={EXPERIMENTS[parameter]}):",
        "",
        f"| method | protocol | {parameter} | global | mean IoU | gain over the default [95 % t] | Holm p | verdict |",
        "|---|---|---|---|---|---|---|---|",
    ]
    verdicts = []
    for (method, protocol), rows in summary.groupby(["method", "protocol"], sort=True):
        rows = rows.sort_values(parameter)
        default = defaults[method]
        for _, row in rows.iterrows():
            is_default = math.isclose(row[parameter], default)
            gain = (
                "(the default)"
                if is_default
                else f"{row['gain']:+.2f} [{row['gain_ci_low']:+.2f}, {row['gain_ci_high']:+.2f}]"
            )
            p = "" if is_default or not math.isfinite(row["p_holm"]) else f"{row['p_holm']:.2g}"
            verdict = "" if is_default else str(row["verdict_holm"])
            lines.append(
                f"| {method} | {protocol} | {row[parameter]:g} | {row['global']:.2f} | {row['mean_iou']:.2f} | "
                f"{gain} | {p} | {verdict} |"
            )
        verdicts.append(default_verdict(rows, method, protocol, parameter, default))
    return [*lines, "", *verdicts]


def default_verdict(rows: pd.DataFrame, method: str, protocol: str, parameter: str, default: float) -> str:
    """One sentence: the value of the highest mean IoU, and whether any value beats the default."""
    best = rows.loc[rows["mean_iou"].idxmax()]
    beating = rows[rows["verdict_holm"] == "holds"]
    who = "ours" if method == OURS else method
    lead = (
        f"the default {parameter} = {default:g} has the highest mean IoU"
        if math.isclose(best[parameter], default)
        else f"{parameter} = {best[parameter]:g} has the highest mean IoU, {best['gain']:+.2f} "
        f"[{best['gain_ci_low']:+.2f}, {best['gain_ci_high']:+.2f}] over the default"
    )
    if len(beating):
        values = ", ".join(f"{v:g}" for v in beating[parameter])
        verb = "beats" if len(beating) == 1 else "beat"
        return f"- {who}, {protocol} protocol: {lead}; {parameter} = {values} {verb} the default after Holm."
    return f"- {who}, {protocol} protocol: {lead}; no value beats the default after Holm."


def bounds_lines(table2: Path) -> list[str]:
    """What bounds every sweep value: the floors and the superpixel oracle (marked) of the same
    split's Table II, mean IoU with its 95 % t interval over the sequences (Table II scores its own
    frames, every score_every-th, so its rows are the bounds, not a sweep point)."""
    if not table2.is_file():
        return []
    means = pd.read_csv(table2)
    means = means[(means["sequence"] == "mean") & (means["role"].str.startswith(("floor", "ORACLE")))]
    lines = ["| bound (Table II of this split) | protocol | mean IoU [95 % t] |", "|---|---|---|"]
    for row in means.itertuples():
        lines.append(
            f"| {row.method} ({row.role}) | {row.protocol} | {row.mean_iou:.2f} "
            f"[{row.mean_iou_ci_low:.2f}, {row.mean_iou_ci_high:.2f}] |"
        )
    return [*lines, ""]


def reading(results: Path) -> str:
    """The Markdown of every sweep table under `results`/tables (those that exist)."""
    git = git_state(REPO)
    code = f"commit {git['commit'][:10]}" if git["commit"] else "unknown code"
    parts = [
        f"Development split ({results.name}/, 8 sequences), mean rows over the sequences; read at {code}. "
        "Gains are paired by sequence against the default's run of the same method and protocol; "
        "Holm's correction is over the other values of that method and protocol.",
        "",
    ]
    parts += bounds_lines(results / "tables" / "propagation_table2.csv")
    found = 0
    for parameter, experiment in EXPERIMENTS.items():
        path = results / "tables" / f"sweep_{parameter}.csv"
        if not path.is_file():
            continue
        found += 1
        table = pd.read_csv(path)
        defaults = default_values(compose_config([f"experiment={experiment}"]), parameter, table["method"])
        parts += [*parameter_reading(table, parameter, defaults), ""]
    if not found:
        raise FileNotFoundError(f"{results}/tables has no sweep table yet: run make reproduce-sweeps")
    return "\n".join(parts)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--results", type=Path, default=REPO / "results_dev")
    parser.add_argument("--out", type=Path, help="write the Markdown here (default: print it)")
    args = parser.parse_args()
    return emit_section(lambda: reading(args.results), args.out, (FileNotFoundError,))


if __name__ == "__main__":
    sys.exit(main())

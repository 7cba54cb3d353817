"""The clean synthetic world against the realistic one, from the two runs' tables.

    python -m labelprop.studies.world_comparison --clean results_clean --realistic results [--out FILE]

Writes a Markdown section (for docs/results.md's generated `worlds` block): Table II's mean rows of
both runs side by side with the difference, paper 1's claim in each world (read from each run's
Table II differences, Holm's correction over the two worlds), and the realistic run's sensor
realism table. Every number is read from the runs' CSV/Markdown tables; nothing is typed.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import pandas as pd

from labelprop.evaluation.family import family_columns, gain_text
from labelprop.evaluation.multiple_testing import CORRECTION
from labelprop.evaluation.table2 import DIFFERENCE_COLUMNS, paper_gain
from labelprop.reporting.docs_block import emit_section

METRICS = ("global", "average_per_class", "mean_iou")
"""Table II's three metrics, in the paper's order."""
KEYS = ("protocol", "method")


class ComparisonError(ValueError):
    """A run's table is missing: the message says which run to make."""


def _table(results: Path, name: str, how: str) -> Path:
    path = results / "tables" / name
    if not path.is_file():
        raise ComparisonError(f"{path}: missing; {how}")
    return path


def table2_means(path: Path) -> pd.DataFrame:
    """Mean rows of a Table II CSV: protocol, method, variant and the three metrics."""
    table = pd.read_csv(path)
    means = table[table["sequence"] == "mean"]
    return means[["protocol", "method", "variant", *METRICS]].reset_index(drop=True)


def side_by_side(clean: pd.DataFrame, realistic: pd.DataFrame) -> pd.DataFrame:
    """One row per (protocol, method) found in both runs: each metric clean, realistic and the
    change (realistic - clean), in points."""
    merged = clean.merge(realistic, on=list(KEYS), suffixes=("_clean", "_realistic"))
    columns = {key: merged[key] for key in KEYS}
    columns["variant_clean"] = merged["variant_clean"]
    columns["variant_realistic"] = merged["variant_realistic"]
    for metric in METRICS:
        columns[f"{metric}_clean"] = merged[f"{metric}_clean"]
        columns[f"{metric}_realistic"] = merged[f"{metric}_realistic"]
        columns[f"{metric}_change"] = merged[f"{metric}_realistic"] - merged[f"{metric}_clean"]
    return pd.DataFrame(columns)


PAPER_CLAIM = ("projection_paper", "optical_flow")
"""Paper 1's claim: its method as written beats the optical-flow baseline (Table II's first difference)."""


def paper_claim(differences: Path, protocol: str = "keyframes", metric: str = "global") -> dict:
    """Paper 1's claim on one run, as its Table II differences table tested it (the paired t-test
    over the sequences; with one sequence, the block bootstrap of its frames), uncorrected."""
    table = pd.read_csv(differences)
    rows = table[
        (table["difference"] == " - ".join(PAPER_CLAIM))
        & (table["sequence"] == "mean")
        & (table["protocol"] == protocol)
        & (table["metric"] == metric)
    ]
    if rows.empty:
        return {**{c: float("nan") for c in DIFFERENCE_COLUMNS}, "units": 0, "test": "", "verdict": "undecided"}
    return {c: rows.iloc[0][c] for c in DIFFERENCE_COLUMNS}


def paper_projection_gain(metric: str = "global") -> float:
    """Paper 1's Table II mean: its method minus optical flow, in points."""
    return paper_gain(*PAPER_CLAIM, metric)


def claim_lines(claims: dict[str, dict], metric: str = "global") -> list[str]:
    """One line per world: paper 1's claim before and after Holm's correction over the worlds."""
    frame = pd.DataFrame(list(claims.values()))
    frame["paper_gain"] = paper_gain(*PAPER_CLAIM, metric)
    frame = family_columns(frame, gain="value", units="units")
    return [
        f"- {world}: {' - '.join(PAPER_CLAIM)} = {gain_text(row, 'value', unit=' points')} {metric}, over "
        f"{int(row['units'])} {'sequences' if row['test'].endswith('sequences') else 'frames'}: "
        f"**{row['reading']}** (after {CORRECTION}'s correction over the {len(frame)} worlds; "
        f"uncorrected: {row['verdict']})."
        for world, (_, row) in zip(claims, frame.iterrows())
    ]


def comparison_markdown(clean_results: Path, realistic_results: Path) -> str:
    """The Markdown section comparing the two runs."""
    clean_path = _table(clean_results, "propagation_table2.csv", "run the clean world first: make reproduce-clean")
    clean = table2_means(clean_path)
    realistic_path = _table(realistic_results, "propagation_table2.csv", "run the default experiment: make reproduce")
    realistic = table2_means(realistic_path)
    realism = _table(realistic_results, "sensor_realism.md", "run the default experiment: make reproduce")
    clean_differences = _table(
        clean_results, "propagation_table2_differences.csv", "run the clean world first: make reproduce-clean"
    )
    differences = _table(
        realistic_results, "propagation_table2_differences.csv", "run the default experiment: make reproduce"
    )
    frame = side_by_side(clean, realistic)
    lines = [
        "## Clean world against realistic scenes",
        "",
        "Generated by `python -m labelprop.studies.world_comparison` from "
        f"`{clean_results}/tables/propagation_table2.csv` "
        f"(`experiment=paper_clean`) and `{realistic_results}/tables/propagation_table2.csv` (the default experiment): "
        "Table II's mean over the 8 sequences, in %, and the change in points.",
        "",
        frame.to_markdown(index=False, floatfmt=".4g"),
        "",
        "Paper 1's claim, its method as written beats the optical-flow baseline (paper: "
        f"{paper_projection_gain():+.1f} points global on SUN3D), on the keyframe protocol, as each run's "
        "`propagation_table2_differences.csv` tests it:",
        "",
        *claim_lines({"clean world": paper_claim(clean_differences), "realistic scenes": paper_claim(differences)}),
        "",
        "Rows compared (Table II methods present in both runs): "
        + ", ".join(f"`{m}`" for m in dict.fromkeys(frame["method"]))
        + ".",
        "",
        "### Sensor realism of the default experiment",
        "",
    ]
    body = realism.read_text().strip().splitlines()
    if body and body[0].startswith("# "):
        body = body[1:]
    while body and not body[0].strip():
        body = body[1:]
    lines += body
    return "\n".join(lines).strip() + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m labelprop.studies.world_comparison", description=__doc__.split("\n\n")[0]
    )
    parser.add_argument(
        "--clean", type=Path, default=Path("results_clean"), help="results folder of experiment=paper_clean"
    )
    parser.add_argument(
        "--realistic", type=Path, default=Path("results"), help="results folder of the default experiment"
    )
    parser.add_argument("--out", type=Path, help="write the section here (default: print it)")
    args = parser.parse_args(argv)
    return emit_section(lambda: comparison_markdown(args.clean, args.realistic), args.out, (ComparisonError,))


if __name__ == "__main__":
    raise SystemExit(main())

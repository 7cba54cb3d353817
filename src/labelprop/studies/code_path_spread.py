"""How far the headline numbers move when the numeric libraries take other code paths, as they do
on another CPU: the default run against the same run with numpy's, OpenBLAS's and oneDNN's SIMD
kernels held back (`make reproduce-code-paths`, results_code_paths/).

    python -m labelprop.studies.code_path_spread [--runs results results_code_paths] [--out build/code_paths.md]

Reports which tables are byte-identical between the runs, every headline number of both (Table
II's mean rows, Table III, paper 2's Table 3) with its difference, and every claim's verdict after
Holm in both: a verdict that differs is fragile, and the front page must not lean on it.
"""

from __future__ import annotations

import argparse
import filecmp
import sys
from pathlib import Path

import pandas as pd

from labelprop.reporting.docs_block import emit_section

REPO = Path(__file__).resolve().parents[3]
# what `make reproduce-code-paths` sets: the kernels of a CPU with SSE4.2 and no AVX
CODE_PATHS = {
    "NPY_DISABLE_CPU_FEATURES": "X86_V3 X86_V4 AVX512_ICL AVX512_SPR",  # numpy 2 dispatches by these groups
    "OPENBLAS_CORETYPE": "Nehalem",
    "ONEDNN_MAX_CPU_ISA": "SSE41",
}
METRICS = ("global", "mean_iou")


def headline_numbers(tables: Path) -> pd.DataFrame:
    """(number, value) of the run's headline: Table II's mean rows per protocol and method,
    Table III's sets, paper 2's Table 3 average row; the tables the run lacks are left out."""
    rows = []
    table2 = tables / "propagation_table2.csv"
    if table2.is_file():
        frame = pd.read_csv(table2)
        for _, row in frame[frame["sequence"] == "mean"].iterrows():
            for metric in METRICS:
                rows.append((f"Table II {row['protocol']} {row['method']} {metric}", float(row[metric])))
    table3 = tables / "propagation_table3.csv"
    if table3.is_file():
        for _, row in pd.read_csv(table3).iterrows():
            for metric in ("global", "iou"):
                if pd.notna(row.get(metric)):
                    rows.append((f"Table III {row['train_set']} {metric}", float(row[metric])))
    mapping = tables / "mapping_table3.csv"
    if mapping.is_file():
        average = pd.read_csv(mapping).set_index("scene").loc["average"]
        for column in ("baseline", "ours", "gain"):
            rows.append((f"paper 2 Table 3 {column}", float(average[column])))
    return pd.DataFrame(rows, columns=["number", "value"])


def verdicts(tables: Path) -> pd.DataFrame:
    """(claim, verdict after Holm, reading) of every mean-row claim of Tables II and III: the
    reading is the verdict or, for an undecided one, why (the paper's effect ruled out, or the run
    too small to test it)."""
    rows = []
    differences = tables / "propagation_table2_differences.csv"
    if differences.is_file():
        frame = pd.read_csv(differences)
        for _, row in frame[frame["sequence"] == "mean"].iterrows():
            claim = f"Table II {row['protocol']} {row['difference']} {row['metric']}"
            rows.append((claim, str(row["verdict_holm"]), str(row["reading"])))
    tests = tables / "propagation_table3_tests.csv"
    if tests.is_file():
        for _, row in pd.read_csv(tests).iterrows():
            claim = f"Table III {row['schedule']} {row['claim']} {row['metric']}"
            rows.append((claim, str(row["verdict_holm"]), str(row["reading"])))
    return pd.DataFrame(rows, columns=["claim", "verdict", "reading"])


def identical_tables(first: Path, second: Path) -> tuple[list[str], list[str]]:
    """(names byte-identical in both runs, names that differ) of the CSV tables both runs have."""
    names = sorted(p.name for p in first.glob("*.csv") if (second / p.name).is_file())
    same = [n for n in names if filecmp.cmp(first / n, second / n, shallow=False)]
    return same, [n for n in names if n not in same]


def spread_markdown(first: Path, second: Path) -> str:
    """The comparison of two runs' tables folders (`<run>/tables`)."""
    a, b = first / "tables", second / "tables"
    same, differ = identical_tables(a, b)
    numbers = headline_numbers(a).merge(headline_numbers(b), on="number", suffixes=("_a", "_b"))
    numbers["difference"] = numbers["value_b"] - numbers["value_a"]
    claims = verdicts(a).merge(verdicts(b), on="claim", suffixes=("_a", "_b"))
    fragile = claims[claims["verdict_a"] != claims["verdict_b"]]
    lines = [
        f"`{first.name}/` against `{second.name}/` (the second with "
        + ", ".join(f"`{k}={v}`" for k, v in CODE_PATHS.items())
        + ").",
        "",
        f"Byte-identical tables: {len(same)} of {len(same) + len(differ)}"
        + (f" ({', '.join(same)})" if same else "")
        + (f"; differing: {', '.join(differ)}." if differ else "."),
        "",
        f"Largest move of a headline number: {numbers['difference'].abs().max():.2f} points"
        if len(numbers)
        else "No headline number in both runs.",
        "",
        f"| number | {first.name} | {second.name} | difference |",
        "|---|---|---|---|",
        *(
            f"| {r.number} | {r.value_a:.2f} | {r.value_b:.2f} | {r.difference:+.2f} |"
            for r in numbers.itertuples()
            if abs(r.difference) > 0
        ),
        "",
        f"Numbers that did not move at all: {int((numbers['difference'] == 0).sum())} of {len(numbers)}.",
        "",
        f"Claims whose verdict after Holm differs between the runs (fragile): {len(fragile)} of {len(claims)}.",
    ]
    if len(fragile):
        lines += ["", f"| claim | {first.name} | {second.name} |", "|---|---|---|"]
        lines += [f"| {r.claim} | {r.verdict_a} | {r.verdict_b} |" for r in fragile.itertuples()]
    reasons = claims[(claims["verdict_a"] == claims["verdict_b"]) & (claims["reading_a"] != claims["reading_b"])]
    lines += [
        "",
        f"Claims with the same verdict whose reading gives another reason for it (an undecided claim: the paper's "
        f"effect ruled out, or the run too small to test it): {len(reasons)} of {len(claims)}.",
    ]
    if len(reasons):
        lines += ["", f"| claim | verdict | {first.name} | {second.name} |", "|---|---|---|---|"]
        lines += [f"| {r.claim} | {r.verdict_a} | {r.reading_a} | {r.reading_b} |" for r in reasons.itertuples()]
    return "\n".join(lines) + "\n"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", nargs=2, type=Path, default=[REPO / "results", REPO / "results_code_paths"])
    parser.add_argument("--out", type=Path, help="write the Markdown here (default: print it)")
    args = parser.parse_args()
    return emit_section(lambda: spread_markdown(*args.runs), args.out, (FileNotFoundError, KeyError))


if __name__ == "__main__":
    sys.exit(main())

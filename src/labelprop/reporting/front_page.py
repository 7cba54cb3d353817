"""The README's headline block: each paper's tables in a few rows and which of its claims hold.

    python -m labelprop.reporting.front_page --results results [--out results/front_page.md] [--power DIR ...]

A newcomer reads the main numbers and the verdicts without scrolling through every table; the
full page of every table is `results/summary.md` (docs/results.md). Every number and verdict
is copied from the run: paper 1's rows and verdicts from the reading pages the workflow writes
(`tables/*_reading.md`, also on the stage pages), paper 2's cells as its CSV tables spell them,
so the front page cannot drift from them.
A table the run did not build (a smoke run, an experiment without the ablation) is left out.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from labelprop.errors import InputError
from labelprop.reporting.docs_block import emit_section
from labelprop.reporting.summary import markdown_rows, read_csv_text

PROVENANCE = ("- experiment:", "- code:")
"""The lines of the summary page that say which run and which commit the numbers come from."""

PROTOCOL = "keyframes"  # Table II's protocol on the front page (paper 1's); docs/propagation.md has both
FAMILY_LINE = "Family of claims"
"""How a reading page's sentence declaring its family of claims starts (labelprop.evaluation.family's
FAMILY_PREFIX; this layer cannot import it): the front page keeps that sentence with the claims."""


def _table(path: Path) -> tuple[list[str], list[list[str]]]:
    """(header, rows) of a table the workflow wrote, as the CSV spells them."""
    try:
        return read_csv_text(path)
    except (OSError, ValueError) as exc:
        raise InputError(path, f"unreadable table ({exc}); rerun the workflow (make reproduce)") from exc


def _rows(
    path: Path, key: str, keep: tuple[str, ...], columns: list[str], table: tuple[list[str], list] | None = None
) -> list[list[str]]:
    """`columns` of the rows whose `key` column reads one of `keep`, as the CSV spells them: the
    front page never re-rounds a number. `table`: the file's (header, rows) where already read."""
    header, rows = table or _table(path)
    try:
        at = [header.index(c) for c in [key, *columns]]
    except ValueError as exc:
        raise InputError(path, f"unreadable table ({exc}); rerun the workflow (make reproduce)") from exc
    return [[row[k] for k in at[1:]] for row in rows if row[at[0]] in keep]


def _reading(path: Path, start: str | None = None, stop: str | None = None) -> list[str]:
    """The table rows and claim lines of a reading page the workflow wrote, optionally only those
    between the line starting with `start` and the next line starting with `stop`, with the
    page's sentence declaring its family of claims (wherever it stands) before the claims."""
    lines = path.read_text().splitlines()
    family = [line for line in lines if line.startswith(FAMILY_LINE)][:1]
    if start is not None:
        first = next((k for k, line in enumerate(lines) if line.startswith(start)), None)
        if first is None:
            raise InputError(path, f"no line starting with {start!r}: rerun the workflow (make reproduce)")
        after = next((k for k in range(first + 1, len(lines)) if stop and lines[k].startswith(stop)), len(lines))
        lines = lines[first + 1 : after]
    kept, previous = [], None
    for line in lines:
        kind = "table" if line.startswith("|") else "claim" if line.startswith("- ") else None
        if kind is None:
            continue
        if kind == "claim" and previous != "claim" and family:
            kept += ([""] if kept else []) + [family.pop()]
            previous = "family"
        if previous is not None and kind != previous:
            kept.append("")
        kept.append(line)
        previous = kind
    return kept


def provenance(results: Path) -> list[str]:
    summary = results / "summary.md"
    if not summary.is_file():
        return []
    return [line for line in summary.read_text().splitlines() if line.startswith(PROVENANCE)]


def paper1_lines(tables: Path) -> list[str]:
    lines = []
    table2 = tables / "propagation_table2_reading.md"
    if table2.is_file():
        lines += [
            f"**Paper 1, Table II**: label propagation, `{PROTOCOL}` protocol, mean over the sequences in %, "
            "95 % t interval over the sequences; each claim before and after Holm's correction, with the smallest "
            "gain the run could detect ([docs/propagation.md](docs/propagation.md), "
            "[docs/statistics.md](docs/statistics.md)).",
            "",
            *_reading(table2, f"**Protocol `{PROTOCOL}`**", "**"),
            "",
        ]
    table3 = tables / "propagation_table3_reading.md"
    if table3.is_file():
        lines += [
            "**Paper 1, Table III**: SegNet trained on each set, mean ± standard deviation over seeds, in % "
            "([docs/segnet.md](docs/segnet.md)).",
            "",
            *_reading(table3),
            "",
        ]
    return lines


def table3_claims(markdown: Path) -> list[str]:
    """Paper 2's Table 3 claim sentences of a run's mapping_table3.md (none where it is missing)."""
    if not markdown.is_file():
        return []
    return [line for line in markdown.read_text().splitlines() if line.startswith("Paper 2's claim")]


def paper2_lines(tables: Path) -> list[str]:
    lines = []
    table1 = tables / "mapping_table1.csv"
    if table1.is_file():
        columns = ["method", "ue_3d", "ue_3d_median", "mean_segment_frames", "switch_fraction", "segments_total"]
        rows = _rows(table1, "scene", ("mean",), columns)
        lines += [
            "**Paper 2, Table 1**: segmentations, mean over the scenes ([docs/segmentation.md](docs/segmentation.md)).",
            "",
            *markdown_rows(
                ["method", "3D undersegmentation", "median", "frames a segment lives", "switch fraction", "segments"],
                rows,
            ),
            "",
        ]
    table2 = tables / "mapping_table2.csv"
    if table2.is_file():
        rows = _rows(table2, "class", ("per-pixel", "per-class"), ["class", "ours", "paper"])
        lines += [
            "**Paper 2, Table 2**: the segment classifier, leave one scene out, in % "
            "([docs/mapping.md](docs/mapping.md)).",
            "",
            *markdown_rows(["", "ours", "paper 2"], rows),
            "",
        ]
    table3 = tables / "mapping_table3.csv"
    if table3.is_file():
        table = _table(table3)
        bounded = "ceiling_oracle" in table[0]
        columns = ["floor", "baseline", "ours", "ceiling_oracle"] if bounded else ["baseline", "ours"]
        rows = _rows(table3, "scene", ("average",), columns + ["paper_baseline", "paper_ours"], table)
        lines += [
            "**Paper 2, Table 3**: voxel accuracy of the map, mean over the scenes, in %.",
            "",
            *markdown_rows(
                (["floor"] if bounded else [])
                + ["majority vote", "dense CRF (ours)"]
                + (["ceiling (ORACLE: segments given their true class)"] if bounded else [])
                + ["paper 2: vote", "paper 2: dense CRF"],
                rows,
            ),
            "",
        ]
        claims = table3_claims(table3.with_suffix(".md"))
        if claims:
            lines += [*claims, ""]
    ablation = tables / "mapping_table3_ablation_reading.md"
    if ablation.is_file():
        lines += [
            "Paper 2's claims, cell against cell of Table 3 taken apart, paired over the scenes "
            "([docs/mapping_ablation.md](docs/mapping_ablation.md)):",
            "",
            *_reading(ablation),
            "",
        ]
    return lines


def segnet_claims(reading: Path) -> list[str]:
    """Paper 1's Table III claim lines of a run's propagation_table3_reading.md, with its family
    sentence and its closing verdict sentence (none where the page is missing)."""
    if not reading.is_file():
        return []
    lines = reading.read_text().splitlines()
    closing = [line for line in lines if line.startswith(("After ", "Every model trained"))]
    return _reading(reading, "Paper 1's claims") + ([""] + closing if closing else [])


def power_lines(runs: list[Path]) -> list[str]:
    """The claims again from the runs made large enough to decide them (experiment=mapping_power:
    paper 2's Table 3 on 24 scenes; experiment=table3_power: paper 1's Table III on 16 seeds trained
    to convergence), each under the line naming its run and commit."""
    lines = []
    for run in runs:
        claims = segnet_claims(run / "tables" / "propagation_table3_reading.md")
        claims += table3_claims(run / "tables" / "mapping_table3.md")
        if not claims:
            continue
        if not lines:
            lines += ["**With power to decide**: the same claims on runs sized to see the paper's effect.", ""]
        lines += [f"Run `{run.name}/`:", "", *provenance(run), "", *claims, ""]
    return lines


def front_page(results: str | Path, power: list[str | Path] = ()) -> str:
    results = Path(results)
    tables = results / "tables"
    if not tables.is_dir():
        raise InputError(tables, "no tables yet: run the workflow first (make reproduce)")
    body = paper1_lines(tables) + paper2_lines(tables)
    if not body:
        raise InputError(tables, "none of the papers' tables is here: run the workflow first (make reproduce)")
    lines = [
        "Generated by `make docs` from the tables of the run in "
        f"`{results.name}/`; every table in full: [docs/results.md](docs/results.md).",
        "",
        *provenance(results),
        "",
        *body,
        *power_lines([Path(run) for run in power]),
    ]
    return "\n".join(lines).rstrip("\n") + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--results", default="results", help="the run's results folder")
    parser.add_argument("--out", type=Path, help="write here (default: standard output)")
    parser.add_argument(
        "--power",
        action="append",
        default=[],
        help="a run sized to decide a claim (results_mapping_power, results_table3_power)",
    )
    args = parser.parse_args(argv)
    return emit_section(lambda: front_page(args.results, args.power), args.out, (InputError,))


if __name__ == "__main__":
    sys.exit(main())

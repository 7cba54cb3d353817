"""One table of every stage against its peer library, from the benchmark reports of `make bench`.

    .venv/bin/python benchmarks/summary.py      -> benchmarks/out/summary.{md,json}

Each benchmark's JSON report may carry "comparisons" (benchlib.comparison rows: our figure, the
peer's measured in the same run, the ratio, the target). A missing report is named, not
skipped silently: run its benchmark first.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from benchlib import OUT  # noqa: E402

REPORTS = ("propagation", "optical_flow", "superpixels", "poses", "mapping", "synthetic", "segnet", "own_video")


def figure(value, unit: str) -> str:
    return "" if value is None else f"{value:.3g} {unit}"


def verdict(row: dict) -> str:
    if row["target"] is None:
        return ""
    sign = ">=" if row["higher_is_better"] else "<="
    return f"{'met' if row['target_met'] else 'missed'} ({sign} {row['target']:g})"


def summary_rows(out: Path = OUT) -> tuple[list[dict], list[str]]:
    """(comparison rows with their report's name and peak memory, names of missing reports)."""
    rows, missing = [], []
    for name in REPORTS:
        path = out / f"{name}.json"
        if not path.is_file():
            missing.append(name)
            continue
        report = json.loads(path.read_text())
        peak = report.get("max_rss_mib", report.get("peak_rss_mb"))
        rows += [{**row, "report": name, "peak_rss_mib": peak} for row in report.get("comparisons", [])]
    return rows, missing


def markdown(rows: list[dict], missing: list[str]) -> str:
    lines = [
        "| stage | ours | peer (same run) | peer's figure | ours / peer | target | peak RSS |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    for r in rows:
        ratio = "" if r["ratio"] is None else f"{r['ratio']:.2f}"
        peak = "" if r["peak_rss_mib"] is None else f"{r['peak_rss_mib']:.0f} MiB"
        stage = r["stage"] + (f" ({r['note']})" if r["note"] else "")
        lines.append(
            f"| {stage} | {figure(r['ours'], r['unit'])} | {r['peer_name']} | "
            f"{figure(r['peer'], r['unit'])} | {ratio} | {verdict(r)} | {peak} |"
        )
    text = (
        "\n".join(lines)
        + "\n\nOne core, 640x480, CPU seconds of the benchmark process (`make bench`), unless a row's note "
        + "says otherwise. "
        + "Ratio: ours over the peer's time, or the peer's rate over ours for frames/s; "
        + "below 1 is better than the peer.\n"
    )
    if missing:
        text += f"\nNot measured in this run (report missing): {', '.join(missing)}.\n"
    return text


def main() -> None:
    rows, missing = summary_rows()
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "summary.json").write_text(json.dumps(rows, indent=1) + "\n")
    text = markdown(rows, missing)
    (OUT / "summary.md").write_text(text)
    print(text, end="")


if __name__ == "__main__":
    main()

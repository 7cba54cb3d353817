"""Shared by the benchmark scripts: where results go, how peak memory is read, and the one shape
a comparison with a peer library takes (collected by benchmarks/summary.py into the README table)."""

from __future__ import annotations

import json
import resource
from pathlib import Path

from labelprop.memory import keep_freed_memory

OUT = Path(__file__).resolve().parent / "out"


def pipeline_allocator() -> bool:
    """Run with the allocator setting every workflow job has (labelprop.memory), so a benchmark
    measures what the stage costs in the pipeline."""
    return keep_freed_memory()


def peak_rss_mib() -> float:
    """Peak resident memory of this process so far, in MiB (Linux reports KiB)."""
    return round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1)


def comparison(
    stage: str,
    unit: str,
    ours: float,
    peer_name: str,
    peer: float | None,
    target: float | None = None,
    higher_is_better: bool = False,
    note: str = "",
) -> dict:
    """One row of the speed summary: our time (or rate) against a peer's measured in the same run.

    ratio = ours / peer for times (below 1: we are faster) and peer / ours for rates
    (frames per second), so below 1 always means better than the peer. target_met compares our
    figure with the issue's target in the same unit; None where no target is set."""
    ratio = None
    if peer:
        ratio = round((peer / ours) if higher_is_better else (ours / peer), 3)
    met = None
    if target is not None:
        met = bool(ours >= target) if higher_is_better else bool(ours <= target)
    return {
        "stage": stage,
        "unit": unit,
        "ours": round(float(ours), 4),
        "peer_name": peer_name,
        "peer": None if peer is None else round(float(peer), 4),
        "ratio": ratio,
        "target": target,
        "target_met": met,
        "higher_is_better": higher_is_better,
        "note": note,
    }


def write_report(name: str, report: dict) -> None:
    """Print the report and keep it as benchmarks/out/<name>.json. A report's "comparisons" key,
    a list of comparison() rows, is what benchmarks/summary.py tabulates."""
    OUT.mkdir(parents=True, exist_ok=True)
    text = json.dumps(report, indent=1) + "\n"
    (OUT / f"{name}.json").write_text(text)
    print(text, end="")

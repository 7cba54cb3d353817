"""Shared by the benchmark scripts: where results go and how peak memory is read."""

from __future__ import annotations

import json
import resource
from pathlib import Path

OUT = Path(__file__).resolve().parent / "out"


def peak_rss_mib() -> float:
    """Peak resident memory of this process so far, in MiB (Linux reports KiB)."""
    return round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1)


def write_report(name: str, report: dict) -> None:
    """Print the report and keep it as benchmarks/out/<name>.json."""
    OUT.mkdir(parents=True, exist_ok=True)
    text = json.dumps(report, indent=1) + "\n"
    (OUT / f"{name}.json").write_text(text)
    print(text, end="")

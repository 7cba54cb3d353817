"""Where a run's time went: every job's Snakemake benchmark file, grouped by stage and method.

A job's benchmark file (results/benchmarks/<stage>/<name>.tsv) holds its wall seconds and peak
memory. Per-sequence jobs are named after their sequence, so seconds per frame divide by the
frames the job handled: the frame store's count, or the frames a propagation run labelled.
Timings vary from run to run, so this table sits with the benchmark files, not with the
byte-identical result tables.

    python -m labelprop.studies.speed results     -> results/benchmarks/speed.{csv,md}
"""

from __future__ import annotations

import argparse
import json
import math
import os
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from labelprop.errors import InputError
from labelprop.io.atomic import atomic_write_text
from labelprop.io.propagated import PropagatedLabels
from labelprop.io.tables import write_table

# stages whose jobs each handle one sequence (and are named after it)
PER_SEQUENCE = ("render", "ingest", "poses", "superpixels", "propagation", "realism", "split")
COLUMNS = ["stage", "method", "jobs", "frames", "seconds", "seconds_per_frame", "max_seconds", "peak_rss_mb"]


@dataclass(frozen=True)
class Job:
    stage: str
    name: str
    seconds: float
    peak_rss_mb: float
    finished: float  # the benchmark file's modification time: when the job ended


def read_benchmark(path: Path, stage: str) -> Job:
    """One Snakemake benchmark file (a header line, then one tab-separated row)."""
    try:
        rows = pd.read_csv(path, sep="\t")
        seconds, rss = float(rows["s"].iloc[0]), pd.to_numeric(rows["max_rss"], errors="coerce").iloc[0]
    except (OSError, ValueError, KeyError, IndexError, pd.errors.ParserError) as exc:
        raise InputError(path, f"not a Snakemake benchmark file ({exc})") from exc
    return Job(stage, path.stem, seconds, float(rss) if pd.notna(rss) else float("nan"), path.stat().st_mtime)


def read_jobs(results: Path) -> list[Job]:
    folder = Path(results) / "benchmarks"
    return [read_benchmark(p, p.parent.name) for p in sorted(folder.glob("*/*.tsv"))]


@dataclass(frozen=True)
class Store:
    folder: Path
    n_frames: int


def sequences_of(results: Path) -> dict[str, Store]:
    """Sequence name -> its frame store folder and frame count, over every dataset of the run
    (each sequence.json read once, not once per job)."""
    stores = {}
    for folder in sorted((Path(results) / "data").glob("*/*")):
        if (folder / "sequence.json").is_file():
            with open(folder / "sequence.json") as handle:
                stores[folder.name] = Store(folder, len(json.load(handle).get("frame_ids", [])))
    return stores


def split_name(name: str, sequences) -> tuple[str | None, str]:
    """(sequence, rest) of a per-sequence job name '<sequence>-<rest>' (longest sequence first,
    since names such as hotel-umd hold dashes themselves); (None, name) for other jobs."""
    for sequence in sorted(sequences, key=len, reverse=True):
        if name == sequence or name.startswith(sequence + "-"):
            return sequence, name[len(sequence) + 1 :]
    return None, name


def job_method(stage: str, rest: str) -> str:
    """The method a job ran: the first dash-separated word after its sequence (propagation:
    the method folder; poses: estimate or error; segnet: train or evaluate)."""
    if stage == "realism":
        return "render_clean"
    if stage in ("ingest", "split") or not rest:
        return "all"
    return rest.split("-", 1)[0]


def propagated_frames(results: Path, store: Path, rest: str) -> int | None:
    """Frames a propagation run labelled, from its manifest (the variant folder after the method)."""
    method, _, variant = rest.partition("-")
    run = Path(results) / store.parent.name / store.name / "propagated" / method / variant
    return len(PropagatedLabels(run).frames) if (run / "manifest.json").is_file() else None


def job_row(job: Job, results: Path, stores: dict[str, Store]) -> dict:
    sequence, rest = split_name(job.name, stores) if job.stage in PER_SEQUENCE else (None, job.name)
    if job.stage == "realism":
        sequence, rest = split_name(job.name.removeprefix("clean-"), stores)
    frames = None
    if sequence is not None:
        store = stores[sequence]
        frames = propagated_frames(results, store.folder, rest) if job.stage == "propagation" else store.n_frames
    return {
        "stage": job.stage,
        "method": job_method(job.stage, rest if sequence else job.name),
        "seconds": job.seconds,
        "frames": frames,
        "peak_rss_mb": job.peak_rss_mb,
    }


def speed_table(results: Path, jobs: list[Job] | None = None) -> pd.DataFrame:
    """One row per (stage, method): jobs, frames handled, wall seconds (sum and slowest job),
    seconds per frame where jobs handle frames, and the largest peak memory of a job.
    jobs: the run's read_jobs, when the caller has them already."""
    stores = sequences_of(results)
    jobs = read_jobs(results) if jobs is None else jobs
    rows = pd.DataFrame([job_row(job, results, stores) for job in jobs])
    if rows.empty:
        return pd.DataFrame(columns=COLUMNS)
    grouped = rows.groupby(["stage", "method"], sort=True)
    table = grouped.agg(
        jobs=("seconds", "size"),
        frames=("frames", lambda f: f.sum(min_count=1)),
        seconds=("seconds", "sum"),
        max_seconds=("seconds", "max"),
        peak_rss_mb=("peak_rss_mb", "max"),
    ).reset_index()
    table["seconds_per_frame"] = (table["seconds"] / table["frames"]).where(table["frames"] > 0)
    return table.sort_values("seconds", ascending=False, kind="stable")[COLUMNS].reset_index(drop=True)


def busy_seconds(results: Path, jobs: list[Job] | None = None) -> float:
    """Wall time during which at least one job ran: the union of the jobs' intervals. Jobs that
    run side by side count once, and a later partial rerun adds its own jobs' time only, not the
    wait since the run before (first start to last end would)."""
    jobs = read_jobs(results) if jobs is None else jobs
    busy, end = 0.0, -math.inf
    for start, finish in sorted((j.finished - j.seconds, j.finished) for j in jobs):
        if finish > end:
            busy += finish - max(start, end)
            end = finish
    return busy


def write_speed_table(results: Path) -> Path:
    results = Path(results)
    jobs = read_jobs(results)
    table = speed_table(results, jobs)
    total, span = float(table["seconds"].sum()), busy_seconds(results, jobs)
    notes = (
        f"Wall seconds of every job of the last run, from its Snakemake benchmark file, summed per stage and method; "
        f"{total:.0f} s of jobs in all, {span / 60:.1f} min of wall time with a job running. "
        "seconds_per_frame divides by the frames the jobs handled (a propagation run: the frames it labelled). "
        "peak_rss_mb is the largest peak of one job. Timings vary from run to run; they never enter results/tables/."
    )
    out = results / "benchmarks" / "speed"
    write_table(
        table.round({"seconds": 1, "seconds_per_frame": 4, "max_seconds": 1, "peak_rss_mb": 0}),
        out.with_suffix(".csv"),
        out.with_suffix(".md"),
        title="Speed of the last run, per stage",
        notes=notes,
    )
    atomic_write_text(results / "benchmarks" / "speed_summary.md", run_sentence(table, span, results.name))
    return out.with_suffix(".md")


def run_sentence(table: pd.DataFrame, span: float, results_name: str) -> str:
    """One line for the README and docs/running.md: the run's wall time and its three largest costs."""
    top = ", ".join(f"{r.stage} {r.method} {r.seconds:.0f} s" for r in table.head(3).itertuples())
    return (
        f"Time of the run in `{results_name}/`, measured: {int(table['jobs'].sum())} jobs, "
        f"{table['seconds'].sum():.0f} s of job time on {os.cpu_count()} cores, "
        f"{span / 60:.1f} min of wall time with a job running; the largest costs: {top} "
        f"(docs/speed.md).\n"
    )


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("results", type=Path, help="a run's results folder")
    args = parser.parse_args(argv)
    print(write_speed_table(args.results))


if __name__ == "__main__":
    main()

"""The own-video loop on real Kinect frames, every command of docs/own_video.md timed: the first
`labelprop run`, then one after two more annotations, which must rerun only what reads labels
(the split, the keyframe stretches the new keyframes cut, their gathering), not ingest,
superpixels, poses or the stretches no new keyframe bounds. Target: the second run at most 30 %
of the first (goal 15 %).

150 real 7-Scenes frames from ../shared/data (labelprop.shared_data), ingested with
`sevenscenes`; the annotations are what a person draws in LabelMe, here two polygons a frame
(the top half one class, the bottom half another), so the figures time the loop, not the labels.
Wall seconds of each command on 2 cores (`run -j 2`); peak RSS of the largest job. The walk is
repeated (`--repeats`, 3) in new folders, since a busy machine moves the same run by a third, and
the table is the walk of median ratio. Writes
benchmarks/out/own_video.json, and own_video.md, the walk's table that docs/own_video.md shows
(`make docs`).

    .venv/bin/python benchmarks/bench_own_video.py [--frames 150] [--repeats 3] [--keep DIR]
"""

from __future__ import annotations

import argparse
import json
import re
import resource
import subprocess
import sys
import tempfile
import time
from dataclasses import asdict
from pathlib import Path

from benchlib import OUT, comparison, write_report
from labelprop.calibration.sequence_fit import read_sequence_calibration
from labelprop.cli.project import Project
from labelprop.reporting.summary import git_state
from labelprop.shared_data import REDKITCHEN, SharedDataMissing, find_shared_data

NAME = "kitchen"


def labelprop(root: Path, *args: str) -> tuple[float, str]:
    """Run one `labelprop` command in the project folder `root`: (wall seconds, its output)."""
    start = time.perf_counter()
    result = subprocess.run(
        [sys.executable, "-m", "labelprop.cli", "-C", str(root), *args], capture_output=True, text=True
    )
    seconds = time.perf_counter() - start
    if result.returncode != 0:
        raise SystemExit(f"labelprop {' '.join(args)} failed:\n{result.stdout[-3000:]}\n{result.stderr[-3000:]}")
    return seconds, result.stdout + result.stderr


def annotate(path: Path, classes=("wall", "table")) -> None:
    """Two polygons on the frame, as LabelMe saves them."""
    document = json.loads(path.read_text())
    w, h = document["imageWidth"], document["imageHeight"]
    top = [[0, 0], [w - 1, 0], [w - 1, h / 2], [0, h / 2]]
    bottom = [[0, h / 2], [w - 1, h / 2], [w - 1, h - 1], [0, h - 1]]
    document["shapes"] = [
        {"label": label, "points": points, "shape_type": "polygon"} for label, points in zip(classes, (top, bottom))
    ]
    path.write_text(json.dumps(document))


def annotate_new(folder: Path, done: set) -> list[str]:
    """Annotate every LabelMe file `suggest` wrote since the last call; their frame ids."""
    new = sorted(p for p in folder.glob("*.json") if p.stem not in done)
    for path in new:
        annotate(path)
    done.update(p.stem for p in new)
    return [p.stem for p in new]


def jobs_run(output: str) -> dict[str, int]:
    """Snakemake's job counts by rule from a run's output (its 'Job stats' table)."""
    stats = output.split("Job stats:", 1)[-1] if "Job stats:" in output else ""
    counts = {}
    for rule, count in re.findall(r"^(\w+)\s+(\d+)$", stats, re.M):
        if rule != "total":
            counts[rule] = int(count)
    return counts


def walk_table(report: dict) -> str:
    """The loop's commands with their wall seconds and the jobs each ran, as docs/own_video.md shows it."""
    rows = [
        f"| `{step['command']}` | {step['seconds']:.1f} | "
        + (", ".join(f"{rule} {n}" for rule, n in step["jobs"].items()) or "none")
        + " |"
        for step in report["steps"]
    ]
    git = git_state(Path(__file__).resolve().parents[1])
    code = (
        f"commit {git['commit'][:10]}" + (" with uncommitted changes" if git["dirty"] else "")
        if git["commit"]
        else "unknown code"
    )
    calibration = report["calibration"]
    if calibration["ece_calibrated"] is not None:
        held = (
            f"The review page shows ours' confidence calibrated on the video's own {len(calibration['keyframes'])} "
            f"held-out keyframes ({calibration['pixels']:,} pixels): its error on keyframes the fit did not see "
            f"(ECE, leave one keyframe out) is {100 * calibration['ece_calibrated']:.1f} %, against "
            f"{100 * calibration['ece_raw']:.1f} % for the raw confidence.\n"
        )
    else:
        held = "Too few keyframes to calibrate the confidence on this video.\n"
    return (
        f"{report['frames']} real 7-Scenes frames (`benchmarks/bench_own_video.py` at {code}, 2 cores), annotations "
        "of two polygons a frame:\n\n| command | wall seconds | workflow jobs run |\n| --- | --- | --- |\n"
        + "\n".join(rows)
        + f"\n\nThe second `run` took {report['second_over_first']:.0%} of the first's time "
        f"(target at most 30 %, goal 15 %): the walk of median ratio of {report['walks']} "
        f"({', '.join(f'{r:.0%}' for r in report['ratios'])}); the largest job peaked at "
        f"{report['max_rss_mib']:.0f} MiB. " + held
    )


def walk(source: Path, root: Path, frames: int) -> dict:
    """One walk of the loop in a new project folder `root`: its steps and the figures of its two runs."""
    steps = []  # (command as the docs write it, wall seconds, jobs run)

    def step(shown: str, *args: str) -> str:
        seconds, output = labelprop(root, *args)
        steps.append((shown, seconds, jobs_run(output)))
        return output

    ingest = ("ingest", "sevenscenes", str(source), NAME, "--limit", str(frames))
    step(f"labelprop ingest sevenscenes ... {NAME} --limit {frames}", *ingest)
    folder = root / "results" / "annotations" / NAME
    done: set = set()
    step(f"labelprop suggest {NAME} --budget 3", "suggest", NAME, "--budget", "3")
    first_keyframes = annotate_new(folder, done)
    first_out = step(f"labelprop run {NAME}  (3 annotations)", "run", NAME)
    step(f"labelprop review {NAME} --no-open", "review", NAME, "--no-open")
    step(f"labelprop suggest {NAME} --budget 2", "suggest", NAME, "--budget", "2")
    second_keyframes = annotate_new(folder, done)
    step(f"labelprop run {NAME} -n  (2 more)", "run", NAME, "-n")
    second_out = step(f"labelprop run {NAME}  (2 more)", "run", NAME)
    step(f"labelprop export {NAME} --format png", "export", NAME, "--format", "png")
    project = Project(NAME, root)
    calibration = asdict(read_sequence_calibration(project.calibration(project.config())))
    first_s, second_s = steps[2][1], steps[6][1]
    return {
        "ingest_seconds": round(steps[0][1], 1),
        "first_run": {"keyframes": first_keyframes, "seconds": round(first_s, 1), "jobs": jobs_run(first_out)},
        "second_run": {"new_keyframes": second_keyframes, "seconds": round(second_s, 1), "jobs": jobs_run(second_out)},
        "second_over_first": round(second_s / first_s, 3),
        "calibration": {k: v for k, v in calibration.items() if k != "map"},
        "steps": [{"command": c, "seconds": round(t, 1), "jobs": j} for c, t, j in steps],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--frames", type=int, default=150)
    parser.add_argument(
        "--repeats", type=int, default=3, help="walks; the table shows the one of median ratio (a busy machine varies)"
    )
    parser.add_argument("--keep", type=Path, help="walk in this (new) folder and keep it, to read the jobs' logs")
    args = parser.parse_args()
    try:
        source = find_shared_data(*REDKITCHEN)
    except SharedDataMissing as missing:  # `make bench` runs every benchmark; this one needs real frames
        print(f"skipped: {missing}")
        return
    walks = []
    for number in range(args.repeats):
        with tempfile.TemporaryDirectory(prefix="bench_own_video_") as tmp:
            root = args.keep / f"walk{number}" if args.keep else Path(tmp)
            walks.append(walk(source, root, args.frames))
    ratios = [w["second_over_first"] for w in walks]
    median = sorted(range(len(walks)), key=lambda i: ratios[i])[len(walks) // 2]
    report = {
        "frames": args.frames,
        **walks[median],
        "walks": len(walks),
        "ratios": ratios,
        "max_rss_mib": round(  # the largest job's
            resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024, 1
        ),
    }
    report["comparisons"] = [
        comparison(
            "own video: run after 2 new annotations",
            "fraction of the first run",
            report["second_over_first"],
            "the first run",
            1.0,
            target=0.3,
            note=f"{args.frames} real 7-Scenes frames, median of {len(walks)} walks; goal 0.15",
        )
    ]
    (OUT / "own_video.md").parent.mkdir(parents=True, exist_ok=True)
    (OUT / "own_video.md").write_text(walk_table(report))
    write_report("own_video", report)


if __name__ == "__main__":
    main()

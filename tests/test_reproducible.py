"""Reproducible and robust runs (docs/reproducibility.md): identical reruns whatever the thread
count, a killed run that resumes to the same tables, a command line that refuses what it would
ignore, the summary page and the README block generated from it, and an honest torch build.

Runs are compared with each other, never with fixed numbers: the tables' values change whenever
the renderer or a method does, their equality between two runs of one config must not.
"""

from __future__ import annotations

import glob
import hashlib
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from conftest import REPO, SMOKE_CONFIG, SNAKEMAKE, WORKFLOW_PROFILE, run_snakemake
from labelprop.reporting import docs_block
from labelprop.reporting.summary import headline

SMOKE_GROUP = pytest.mark.xdist_group("smoke")  # the tests that share the smoke runs, on one worker


def digests(workdir: Path) -> dict[str, str]:
    """SHA-256 of every table CSV, every label PNG (propagated labels and confidences, SegNet
    predictions) and every SegNet model of a run, keyed by path relative to the working directory."""
    patterns = [
        "results/tables/*.csv",
        "results/*/*/propagated/*/*/*/*.png",
        "results/segnet/*/*/*/predictions/*/*.png",
        "results/segnet/*/*/*/model.pt",
    ]
    files = sorted({path for pattern in patterns for path in glob.glob(str(workdir / pattern))})
    return {str(Path(f).relative_to(workdir)): hashlib.sha256(Path(f).read_bytes()).hexdigest() for f in files}


def frame_digest(workdir: Path) -> str:
    """One SHA-256 over every rendered or ingested frame of a run (the workflow's input data)."""
    digest = hashlib.sha256()
    for path in sorted(glob.glob(str(workdir / "results" / "data" / "*" / "*" / "*" / "*.png"))):
        digest.update(Path(path).read_bytes())
    return digest.hexdigest()


def assert_same_outputs(run: Path, reference: Path) -> None:
    ours, theirs = digests(run), digests(reference)
    assert any(k.startswith("results/tables/") for k in theirs) and any("/propagated/" in k for k in theirs)
    assert sorted(ours) == sorted(theirs), "the two runs wrote different sets of tables and label images"
    differ = sorted(k for k in theirs if ours[k] != theirs[k])
    # where it starts: both runs read the working tree, so an edit of the renderer between them
    # changes every frame; superpixels that differ on the same frames point at the plane fit
    inputs = (
        ""
        if frame_digest(run) == frame_digest(reference)
        else (" (their rendered frames differ too: the code changed between the two runs, rerun the tests)")
    )
    superpixels = [
        str(Path(f).relative_to(reference))
        for f in sorted(glob.glob(str(reference / "results/*/*/superpixels/*/superpixels.npz")))
        if Path(f).read_bytes() != (run / Path(f).relative_to(reference)).read_bytes()
    ]
    if superpixels and not inputs:
        inputs = f" (superpixels already differ: {superpixels}; see Open3D's RANSAC in docs/reproducibility.md)"
    assert not differ, f"{len(differ)} of {len(theirs)} files differ between the runs{inputs}, e.g. {differ[:8]}"


# --- 1. identical reruns -----------------------------------------------------------------------


@pytest.mark.workflow
@SMOKE_GROUP
def test_no_table_has_a_time_column(smoke_run):
    """Timings live in logs/ and benchmarks/; a seconds column would make reruns differ."""
    for path in sorted((smoke_run / "results" / "tables").glob("*.csv")):
        columns = pd.read_csv(path, nrows=0).columns
        timed = [
            c for c in columns if re.search(r"(^|_)(seconds?|secs?|time|runtime|elapsed|duration|fps)($|_)", c.lower())
        ]
        assert not timed, f"{path.name} has timing columns {timed}"


def test_opencv_optical_flow_does_not_depend_on_its_thread_count(synthetic_store):
    """The optical-flow baseline's DIS and Farneback flow give the same field with 1 and 4 OpenCV
    threads, so scripts may follow LABELPROP_THREADS for OpenCV without changing a label."""
    import cv2

    from labelprop.config.propagation import FarnebackConfig, OpticalFlowConfig
    from labelprop.propagation.flow import dense_flow, to_gray

    ids = synthetic_store.frame_ids
    current, previous = to_gray(synthetic_store.color(ids[1])), to_gray(synthetic_store.color(ids[0]))
    farneback = FarnebackConfig(pyr_scale=0.5, levels=3, winsize=15, iterations=3, poly_n=5, poly_sigma=1.2)
    before = cv2.getNumThreads()
    try:
        for params in (
            OpticalFlowConfig(flow="dis", dis_preset="medium"),
            OpticalFlowConfig(flow="farneback", dis_preset="medium", farneback=farneback),
        ):
            flows = []
            for threads in (1, 4):
                cv2.setNumThreads(threads)
                flows.append(dense_flow(current, previous, params))
            assert flows[0].tobytes() == flows[1].tobytes(), params.flow
    finally:
        cv2.setNumThreads(before)


# --- 2. kill and resume, with two threads a job ------------------------------------------------
# One run checks two things the same way, by comparing its bytes with the uninterrupted
# one-thread run: a kill mid-way loses nothing but the jobs it stopped, and LABELPROP_THREADS=2
# (two OpenMP, BLAS and OpenCV threads a job) changes no table, label or model. A third smoke
# run for either alone would add minutes to the suite and check nothing more.


def started_work(workdir: Path) -> bool:
    """A SegNet checkpoint or model, or a propagation output folder, exists: the run is mid-way."""
    results = workdir / "results"
    return bool(
        glob.glob(str(results / "segnet" / "*" / "it*" / "seed*" / "*.pt"))
        or glob.glob(str(results / "segnet" / "checkpoints" / "*"))
        or glob.glob(str(results / "*" / "*" / "propagated" / "*" / "*"))
    )


@pytest.mark.workflow
@SMOKE_GROUP
def test_a_killed_two_thread_run_resumes_to_the_bytes_of_an_uninterrupted_one_thread_run(smoke_run, tmp_path):
    """SIGKILL to the whole process group (Snakemake and its jobs) mid-run, then `--unlock` and the
    same command again, all with LABELPROP_THREADS=2: the rerun finishes, keeps what was complete
    and ends with the same tables, labels and models as one thread a job, so no table holds a
    timing or a thread-dependent sum."""
    workdir = tmp_path / "killed"
    workdir.mkdir()
    env = {**{k: v for k, v in os.environ.items() if k != "LABELPROP_THREADS"}, "LABELPROP_THREADS": "2"}
    with open(tmp_path / "first.log", "w") as log:
        process = subprocess.Popen(
            [*SNAKEMAKE, *WORKFLOW_PROFILE, "--directory", str(workdir), "-j2", "all", *SMOKE_CONFIG],
            stdout=log,
            stderr=subprocess.STDOUT,
            env=env,
            start_new_session=True,
        )
        deadline = time.monotonic() + 900
        while not started_work(workdir):
            assert process.poll() is None, (
                f"the run ended before it could be killed:\n{(tmp_path / 'first.log').read_text()[-3000:]}"
            )
            assert time.monotonic() < deadline, "no SegNet or propagation output after 15 minutes"
            time.sleep(0.05)
        os.killpg(process.pid, signal.SIGKILL)
        process.wait(timeout=60)
    stores = sorted((workdir / "results" / "data").glob("*/*/sequence.json"))
    assert stores, "the kill came before any sequence was ingested"
    ingested = {path: path.stat().st_mtime_ns for path in stores}

    locked = run_snakemake(workdir, "all", *SMOKE_CONFIG, threads="2")
    assert locked.returncode != 0 and "--unlock" in locked.stdout + locked.stderr  # the kill left the lock
    unlock = run_snakemake(workdir, "--unlock", *SMOKE_CONFIG, threads="2")
    assert unlock.returncode == 0, unlock.stderr[-3000:]
    rerun = run_snakemake(workdir, "all", *SMOKE_CONFIG, threads="2")
    assert rerun.returncode == 0, rerun.stderr[-4000:]
    assert {path: path.stat().st_mtime_ns for path in stores} == ingested, "the rerun redid finished ingests"
    assert_same_outputs(workdir, smoke_run)
    assert "LABELPROP_THREADS=2" in (workdir / "results" / "summary.md").read_text()


# --- 3. strict command line ---------------------------------------------------------------------


def test_a_config_key_other_than_overrides_stops_before_any_job(tmp_path):
    """`--config experiment=smoke` would silently run the default experiment; it fails instead,
    naming the key and showing the overrides form, before a single job (dry run or not)."""
    result = run_snakemake(tmp_path, "-n", "--config", "experiment=smoke")
    output = result.stdout + result.stderr
    assert result.returncode != 0
    assert "unknown --config key 'experiment'" in output
    assert """--config 'overrides=["experiment=smoke"]'""" in output
    result = run_snakemake(tmp_path, "all", "--config", 'overrides=["experiment=smoke"]', "seed=3")
    assert result.returncode != 0 and "unknown --config key 'seed'" in result.stdout + result.stderr
    assert not (tmp_path / "results").exists()


def test_the_profile_and_the_overrides_form_pass_the_check(tmp_path):
    """Neither the default profile nor Snakemake itself adds --config keys of its own."""
    result = run_snakemake(tmp_path, "-n", *SMOKE_CONFIG)
    assert result.returncode == 0, result.stderr[-3000:]
    assert "summary" in result.stdout
    bare = subprocess.run(
        [*SNAKEMAKE, "--directory", str(tmp_path), "-n", "-j1", "summary"], capture_output=True, text=True, timeout=600
    )
    assert bare.returncode == 0, bare.stderr[-3000:]


@pytest.mark.parametrize("value", ["overrides=3", "overrides={experiment: smoke}"])
def test_overrides_must_be_a_list_of_strings(tmp_path, value):
    result = run_snakemake(tmp_path, "-n", "--config", value)
    assert (
        result.returncode != 0
        and "--config overrides must be a list of Hydra overrides" in result.stdout + result.stderr
    )


# --- 4. numbers from the run --------------------------------------------------------------------


@pytest.mark.workflow
@SMOKE_GROUP
def test_summary_holds_every_tables_headline_and_its_provenance(smoke_run):
    results = smoke_run / "results"
    summary = (results / "summary.md").read_text()
    assert "\n- machine: " in summary and "\n- libraries: numpy " in summary  # where the numbers came from
    tables = sorted(p for p in (results / "tables").glob("*.csv") if p.with_suffix(".md").exists())
    assert len(tables) >= 5
    for csv_path in tables:
        assert f"`tables/{csv_path.stem}.md`" in summary, csv_path.stem
        item = headline(csv_path, csv_path.with_suffix(".md"))
        for row in item.rows:
            assert "| " + " | ".join(row) + " |" in summary, (csv_path.stem, row)
    # read independently of labelprop.reporting.summary: Table II's sequence-mean rows, as the CSV spells them
    raw = pd.read_csv(results / "tables" / "propagation_table2.csv", dtype=str, keep_default_na=False)
    means = raw[raw["sequence"] == "mean"]
    assert len(means) >= 2
    for _, row in means.iterrows():
        assert (
            f"| {row['protocol']} | {row['method']} | {row['role']} | {row['variant']} | mean | {row['global']} |"
            in summary
        )
    assert "experiment: `smoke`" in summary and "`experiment=smoke`" in summary
    commit = re.search(r"commit `([0-9a-f]{40})`", summary)
    assert commit, "the summary names no commit"
    known = subprocess.run(
        ["git", "-C", str(REPO), "cat-file", "-e", f"{commit.group(1)}^{{commit}}"], capture_output=True
    )
    assert known.returncode == 0, f"{commit.group(1)} is not a commit of this checkout"
    assert ("uncommitted changes" in summary) != ("clean working tree" in summary)


@pytest.mark.workflow
@SMOKE_GROUP
def test_make_docs_copies_the_summary_into_the_results_page_block_only(smoke_run, tmp_path):
    readme = tmp_path / "results.md"
    shutil.copy(REPO / "docs" / "results.md", readme)
    before = readme.read_text()
    summary = smoke_run / "results" / "summary.md"
    generate = [
        sys.executable,
        "-m",
        "labelprop.reporting.docs_block",
        "--summary",
        str(summary),
        "--readme",
        str(readme),
    ]
    result = subprocess.run(generate, capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    after = readme.read_text()
    provenance = docs_block.run_provenance(summary)
    assert provenance and docs_block.PROVENANCE.fullmatch(provenance)["run"] == "results"
    assert docs_block.read_block(after) == f"{provenance}\n{summary.read_text()}"
    start, end = docs_block.block_span(before)
    new_start, new_end = docs_block.block_span(after)
    assert after[:new_start] == before[:start] and after[new_end:] == before[end:]  # nothing else touched
    check = subprocess.run([*generate, "--check"], capture_output=True, text=True, timeout=120)
    assert check.returncode == 0, check.stdout + check.stderr


def test_docs_block_says_what_is_missing(tmp_path):
    readme, summary = tmp_path / "README.md", tmp_path / "summary.md"
    readme.write_text("# title\n\nno markers here\n")
    summary.write_text("## Headline results\n")
    with pytest.raises(docs_block.DocsBlockError, match="results:begin"):
        docs_block.update_readme(summary, readme)
    readme.write_text(f"# title\n{docs_block.BEGIN}\nold\n{docs_block.END}\nafter\n")
    assert docs_block.update_readme(summary, readme, check=True) and "old" in readme.read_text()
    assert (
        docs_block.update_readme(summary, readme)
        and readme.read_text() == f"# title\n{docs_block.BEGIN}\n## Headline results\n{docs_block.END}\nafter\n"
    )
    assert docs_block.main(["--summary", str(tmp_path / "none.md"), "--readme", str(readme)]) == 2


def test_headline_picks_summary_rows_and_keeps_the_csv_spelling(tmp_path):
    """A table added later (here a made-up sensor-realism table) needs no code to be summarised."""
    path = tmp_path / "sensor_realism.csv"
    path.write_text("statistic,ours,real,verdict\nnoise,0.0100,0.012,ok\nholes,3.5,,off\noverall,1.50,1.2,ok\n")
    item = headline(path)
    assert item.rows == [["overall", "1.50", "1.2", "ok"]] and item.summary_rows and item.total_rows == 3
    path.write_text("scene,accuracy\n" + "".join(f"s{i},{i}\n" for i in range(12)))
    item = headline(path)
    assert not item.summary_rows and len(item.rows) == 8 and item.total_rows == 12


# --- 5. an honest lock --------------------------------------------------------------------------


def make(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        ["make", "-s", "-C", str(REPO), *args, f"BIN={Path(sys.executable).parent}"],
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_setup_checks_which_torch_build_is_installed():
    """`make torch-check` (run by `make setup`) passes for the build the environment has and stops
    with a message naming the other build when asked for it."""
    import torch

    have, other = ("cuda", "cpu") if torch.version.cuda else ("cpu", "cuda")
    ok = make("torch-check", f"TORCH_BUILD={have}")
    assert ok.returncode == 0, ok.stdout + ok.stderr
    wrong = make("torch-check", f"TORCH_BUILD={other}")
    assert wrong.returncode != 0
    assert f"TORCH_BUILD={other}" in wrong.stderr and "docs/gpu.md" in wrong.stderr
    assert make("torch-check", "TORCH_BUILD=rocm").returncode != 0


def test_installed_packages_are_consistent():
    """`pip check` (the last step of `make setup`): no installed package misses a dependency."""
    result = subprocess.run([sys.executable, "-m", "pip", "check"], capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr

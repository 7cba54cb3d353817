"""Shared fixtures: one small synthetic frame store, rendered once per test session."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from labelprop.config.compose import compose_config
from labelprop.datasets.ingest import ingest_sequence
from labelprop.io import FrameStore
from labelprop.shared_data import FORMAT_SAMPLES, REDKITCHEN, SharedDataMissing, find_shared_data

REPO = Path(__file__).resolve().parents[1]


def smoke_config(*overrides: str) -> dict:
    return compose_config(["experiment=smoke", *overrides])


@pytest.fixture(scope="session")
def synthetic_store(tmp_path_factory) -> FrameStore:
    """A 160x120 synthetic sequence of 10 frames with 4 annotated keyframes (paper 1 classes)."""
    config = smoke_config()
    spec = dict(config["experiment"]["propagation_sequences"][0], frames=10, keyframes=4)
    path = tmp_path_factory.mktemp("store") / spec["name"]
    ingest_sequence(config["dataset"], spec, config["classes"]["propagation"], path, progress=False)
    return FrameStore(path)


def shared_data_dir(*parts: str) -> Path:
    """The real sample data folder <shared data>/<parts...> ($LABELPROP_SHARED_DATA, else
    ../shared/data from the project root: labelprop.shared_data); the calling test skips,
    saying where it looked, when it is absent (only development machines have the data)."""
    try:
        return find_shared_data(*parts)
    except SharedDataMissing as missing:
        pytest.skip(str(missing))


@pytest.fixture(scope="session")
def shared_data() -> Path:
    """The folder holding 7scenes-redkitchen/ and format-samples/; skips when it is absent."""
    return shared_data_dir()


@pytest.fixture(scope="session")
def redkitchen() -> Path:
    """7-Scenes redkitchen frames (frame-NNNNNN.color.jpg, .depth.png, .pose.txt)."""
    return shared_data_dir(*REDKITCHEN)


@pytest.fixture(scope="session")
def format_samples() -> Path:
    """One file in each dataset's own encoding (TUM, SUN3D and NYU depth)."""
    return shared_data_dir(*FORMAT_SAMPLES)


# --- Whole-workflow runs of the smoke experiment, shared by every test that needs one ----------
# A smoke run takes two to three minutes on two cores, so the suite makes as few as it can: one
# uninterrupted run with one thread a job (tests/test_workflow.py, tests/test_reproducible.py),
# built once per session, also across pytest-xdist workers (a file lock in the session's shared
# temporary folder), and one killed mid-way and resumed with two threads a job, which
# tests/test_reproducible.py compares with it. `make test` keeps the tests that use them on one
# worker (`--dist loadgroup`, group "smoke") so the other worker is free.

SNAKEMAKE = [sys.executable, "-m", "snakemake", "-s", str(REPO / "Snakefile")]
WORKFLOW_PROFILE = ["--workflow-profile", str(REPO / "workflow" / "profiles" / "default")]
SMOKE_CONFIG = ["--config", 'overrides=["experiment=smoke"]']


def run_snakemake(
    workdir: Path, *args: str, threads: str | None = None, timeout: float = 1200
) -> subprocess.CompletedProcess:
    """snakemake in `workdir` with the default profile; threads: LABELPROP_THREADS (None: unset)."""
    env = {k: v for k, v in os.environ.items() if k != "LABELPROP_THREADS"}
    if threads is not None:
        env["LABELPROP_THREADS"] = threads
    return subprocess.run(
        [*SNAKEMAKE, *WORKFLOW_PROFILE, "--directory", str(workdir), "-j2", *args],
        capture_output=True,
        text=True,
        timeout=timeout,
        env=env,
    )


def shared_smoke_run(tmp_path_factory, worker_id: str, name: str) -> Path:
    """The smoke experiment run to completion in <session temp>/<name>, once per session."""
    from filelock import FileLock

    root = tmp_path_factory.getbasetemp()
    if worker_id != "master":  # xdist: every worker's base temp sits in one per-session folder
        root = root.parent
    workdir, done, failed = root / name, root / f"{name}.seconds", root / f"{name}.failed"
    with FileLock(str(root / f"{name}.lock")):
        if failed.exists():
            pytest.fail(failed.read_text())
        if not done.exists():
            workdir.mkdir(exist_ok=True)
            start = time.monotonic()
            result = run_snakemake(workdir, "all", *SMOKE_CONFIG)
            if result.returncode != 0:
                failed.write_text(f"smoke run {name} failed:\n{result.stdout[-3000:]}\n{result.stderr[-4000:]}")
                pytest.fail(failed.read_text())
            done.write_text(f"{time.monotonic() - start:.1f}\n")
    return workdir


@pytest.fixture(scope="session")
def smoke_run(tmp_path_factory, worker_id) -> Path:
    """Working directory of an uninterrupted smoke run (one thread per job); read-only for tests."""
    return shared_smoke_run(tmp_path_factory, worker_id, "smoke-1thread")

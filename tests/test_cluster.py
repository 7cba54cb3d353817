"""Cluster execution: the SLURM profile plans a valid run, and a small workflow runs through the
cluster-generic executor with a stand-in sbatch, so every job is serialised into a job script and
executed by a separate Snakemake process, as on a cluster."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml

REPO = Path(__file__).resolve().parents[1]
PROFILE = REPO / "workflow" / "profiles" / "slurm"
SNAKEMAKE = [sys.executable, "-m", "snakemake", "-s", str(REPO / "Snakefile")]
SMOKE = 'overrides=["experiment=smoke"]'
RULE_FILES = sorted((REPO / "workflow" / "rules").glob("*.smk"))


def run(workdir: Path, *args: str, timeout: int = 300) -> subprocess.CompletedProcess:
    return subprocess.run(
        [*SNAKEMAKE, "--directory", str(workdir), *args], capture_output=True, text=True, timeout=timeout
    )


def rules_with_bodies():
    for path in RULE_FILES:
        text = path.read_text()
        for match in re.finditer(r"^\s*rule (\w+):\n(.*?)(?=^\s*rule \w+:|\Z)", text, re.S | re.M):
            yield path.name, match.group(1), match.group(2)


def test_every_rule_that_runs_code_declares_memory_and_runtime():
    missing = []
    for name, rule, body in rules_with_bodies():
        if not re.search(r"^\s+(script|shell|run):", body, re.M):
            continue  # aggregate rules (inputs only) are never submitted
        resources = body.split("resources:")[1] if "resources:" in body else ""
        if "mem_mb=" not in resources or "runtime=" not in resources:
            missing.append(f"{name}:{rule}")
    assert not missing, f"rules without mem_mb / runtime: {missing}"


def test_training_rules_ask_for_a_gpu_and_the_profile_routes_them():
    bodies = {rule: body for _, rule, body in rules_with_bodies()}
    assert "gpu=1" in bodies["segnet_train"] and "gpu=1" in bodies["segnet_evaluate"]
    profile = yaml.safe_load((PROFILE / "config.yaml").read_text())
    assert profile["executor"] == "slurm"
    for rule in ("segnet_train", "segnet_evaluate"):
        assert rule in bodies and "slurm_partition" in profile["set-resources"][rule]
    assert {"slurm_account", "slurm_partition", "mem_mb", "runtime"} <= set(profile["default-resources"])


@pytest.mark.workflow
def test_slurm_profile_dry_run_plans_jobs_with_site_resources(tmp_path):
    result = run(tmp_path, "--profile", str(PROFILE), "-n", "results/tables/propagation_table1.csv", "--config", SMOKE)
    assert result.returncode == 0, result.stderr[-3000:]
    out = result.stdout + result.stderr
    assert re.search(r"^ingest\s+2$", out, re.M) and re.search(r"^propagation_table1\s+1$", out, re.M)
    assert "slurm_partition=SITE_CPU" in out and "slurm_account=SITE_ACCOUNT" in out
    assert not (tmp_path / "results").exists()


@pytest.mark.workflow
def test_table1_runs_through_a_cluster_submit_script(tmp_path):
    logs = tmp_path / "sbatch"
    logs.mkdir()
    result = subprocess.run(
        [
            *SNAKEMAKE,
            "--directory",
            str(tmp_path),
            "--executor",
            "cluster-generic",
            "--cluster-generic-submit-cmd",
            str(REPO / "tests" / "fixtures" / "fake_sbatch.sh"),
            "-j",
            "2",
            "--latency-wait",
            "10",
            "--max-status-checks-per-second",
            "5",
            "--seconds-between-status-checks",  # each of the four rounds waits 10 s by default
            "1",
            "results/tables/propagation_table1.csv",
            "--config",
            SMOKE,
        ],
        capture_output=True,
        text=True,
        timeout=600,
        env={**__import__("os").environ, "FAKE_SBATCH_LOGDIR": str(logs)},
    )
    assert result.returncode == 0, result.stderr[-4000:] + "\n".join(p.read_text()[-2000:] for p in logs.glob("*.out"))
    submitted = list(logs.glob("fake*.out"))
    assert len(submitted) == 7, (
        f"render x2, ingest x2, split x2, propagation_table1 each in its own job: {[p.name for p in submitted]}"
    )
    table = pd.read_csv(tmp_path / "results" / "tables" / "propagation_table1.csv").set_index("sequence")
    assert (table.loc["dorm", "kf_all"], table.loc["dorm", "kf_prop"], table.loc["dorm", "kf_eval"]) == (4, 3, 1)
    again = run(tmp_path, "-n", "results/tables/propagation_table1.csv", "--config", SMOKE)
    assert "Nothing to be done" in again.stdout + again.stderr, "jobs run remotely left complete metadata behind"

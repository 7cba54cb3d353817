"""Sweeps: variant rewriting, run expansion, summary table, plot, and the dry-run job list
(changing one swept value re-runs only that value's runs and the sweep's table and plot)."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from labelprop.evaluation.table2 import propagation_table
from labelprop.propagation.variant import (
    optical_flow_variant,
    parse_optical_flow_variant,
    parse_variant,
    projection_variant,
    split_ratio_suffix,
    with_potts,
    with_split_ratio_suffix,
)
from labelprop.studies.sweeps import sweep_runs, sweep_summary

REPO = Path(__file__).resolve().parents[1]
RUNS = {
    "projection": projection_variant("gt", "planes", 2.5, "depth"),
    "optical_flow": optical_flow_variant("dis", "planes", 2.5),
}


def test_variant_rewrites_keep_the_schemes_parseable():
    name = with_split_ratio_suffix(with_potts(RUNS["projection"], 10), 0.25)
    assert name == "poses_gt-sp_planes-potts10-occ_depth-kf0.25"
    assert parse_variant(name) == {"poses": "gt", "superpixels": "planes", "potts": 10.0, "occlusion": "depth"}
    assert split_ratio_suffix(name) == ("poses_gt-sp_planes-potts10-occ_depth", 0.25)
    flow = with_potts(with_split_ratio_suffix(RUNS["optical_flow"], 0.5), 0)
    assert flow == "flow_dis-sp_planes-potts0-kf0.5"
    assert parse_optical_flow_variant(flow)["potts"] == 0.0
    assert split_ratio_suffix(RUNS["projection"]) == (RUNS["projection"], None)
    assert with_split_ratio_suffix(name, None) == "poses_gt-sp_planes-potts10-occ_depth"
    with pytest.raises(ValueError):
        with_split_ratio_suffix(name, 1.0)
    with pytest.raises(ValueError):
        with_potts("flow_dis-sp_planes", 1.0)


def test_sweep_runs_cover_every_method_and_reuse_the_default_split():
    points = sweep_runs(RUNS, "potts", [0, 0.5, 1, 2.5, 5, 10])
    assert len(points) == 12 and {p["method"] for p in points} == set(RUNS)
    assert [p["variant"] for p in points if p["value"] == 2.5] == list(RUNS.values())
    ratios = sweep_runs(RUNS, "split_ratio", [0.25, 0.75], ["projection"], split_ratio=0.75)
    assert [p["variant"] for p in ratios] == [RUNS["projection"] + "-kf0.25", RUNS["projection"]]
    with pytest.raises(ValueError, match="segnet"):
        sweep_runs(RUNS, "potts", [1], ["segnet"])
    with pytest.raises(ValueError, match="repeat"):
        sweep_runs(RUNS, "potts", [1, 1])
    with pytest.raises(ValueError, match="unknown sweep parameter"):
        sweep_runs(RUNS, "seed", [1])


def test_summary_averages_sequences_per_value():
    names = ("unknown", "wall", "floor")
    records, values = [], {}
    for potts, right in ((0.0, 90), (5.0, 60)):
        variant = with_potts(RUNS["projection"], potts)
        values[("projection", variant)] = potts
        for sequence, extra in (("a", 0), ("b", 10)):
            confusion = np.zeros((3, 3), dtype=np.int64)
            confusion[1, 1], confusion[1, 2] = right + extra, 100 - right - extra
            confusion[2, 2] = 100
            records.append(
                {
                    "sequence": sequence,
                    "method": "projection",
                    "variant": variant,
                    "protocol": "keyframes",
                    "confusion": confusion,
                }
            )
    summary = sweep_summary(propagation_table(records, names), values, "potts")
    assert list(summary["potts"]) == [0.0, 5.0]
    # global accuracy per sequence: (right + extra + 100) / 200, then the mean of the two
    assert summary["global"].tolist() == pytest.approx([100 * (190 + 200) / 400, 100 * (160 + 170) / 400])


def test_each_value_is_tested_against_the_default_paired_by_sequence_with_holm():
    """Known answers: gains of 10, 11, 12 points on three sequences are 11 [8.5, 13.5] with
    p = 0.0027, doubled by Holm over the two other values, so the claim holds; gains of -1, 1, 0
    are undecided (p = 1); the default's own row has no gain."""
    from scipy import stats

    from labelprop.studies.sweeps import gains_over_default

    scores = {"d": [50.0, 60.0, 70.0], "a": [60.0, 71.0, 82.0], "b": [49.0, 61.0, 70.0]}
    values = {("ours", "d"): 2.5, ("ours", "a"): 0.0, ("ours", "b"): 5.0}
    table = pd.DataFrame(
        [
            {"protocol": "dense", "method": "ours", "variant": v, "sequence": s, "mean_iou": x}
            for v, row in scores.items()
            for s, x in zip(("s1", "s2", "s3"), row)
        ]
        + [{"protocol": "dense", "method": "ours", "variant": v, "sequence": "mean", "mean_iou": 0.0} for v in scores]
    )
    gains = gains_over_default(table, values, 2.5).set_index("variant")
    assert set(gains.index) == {"a", "b"}
    half = stats.t.ppf(0.975, 2) * 1.0 / np.sqrt(3)
    p = 2 * stats.t.sf(11 * np.sqrt(3), 2)
    assert gains.loc["a", "gain"] == pytest.approx(11.0)
    assert (gains.loc["a", "gain_ci_low"], gains.loc["a", "gain_ci_high"]) == pytest.approx((11 - half, 11 + half))
    assert gains.loc["a", "p_value"] == pytest.approx(p) and gains.loc["a", "p_holm"] == pytest.approx(2 * p)
    assert gains.loc["a", "verdict_holm"] == "holds"
    assert gains.loc["b", "gain"] == pytest.approx(0.0) and gains.loc["b", "verdict_holm"] == "undecided"


def test_optical_flow_is_tested_against_its_own_potts_weight():
    """The baseline's default b is its own (optical_flow.potts): its gains are over its b = 0.5 run,
    ours' over b = 2.5; with optical_flow.potts null it takes the crf group's again."""
    from labelprop.config.compose import compose_config
    from labelprop.propagation.table2_runs import default_runs
    from labelprop.studies.sweeps import default_values, defaults_text, gains_over_default

    config = compose_config(["experiment=dev"])
    defaults = default_values(config, "potts", ["projection_refined", "optical_flow"])
    assert defaults == {"projection_refined": 2.5, "optical_flow": 0.5}
    assert defaults_text(defaults, "potts") == "potts = 2.5; optical_flow: 0.5"
    assert default_runs(config).runs["optical_flow"].endswith("-potts0.5")
    shared = compose_config(["experiment=dev", "optical_flow.potts=null"])
    assert default_runs(shared).runs["optical_flow"].endswith("-potts2.5")
    values = {("ours", "o1"): 1.0, ("ours", "o2"): 2.5, ("optical_flow", "f1"): 1.0, ("optical_flow", "f2"): 2.5}
    table = pd.DataFrame(
        [
            {"protocol": "dense", "method": m, "variant": v, "sequence": s, "mean_iou": x + (v[1] == "2") * k}
            for (m, v) in values
            for k, (s, x) in enumerate(zip(("s1", "s2", "s3"), (50.0, 60.0, 70.0)), start=1)
        ]
    )
    gains = gains_over_default(table, values, {"ours": 2.5, "optical_flow": 1.0}).set_index("variant")
    assert set(gains.index) == {"o1", "f2"}
    assert gains.loc["o1", "gain"] == pytest.approx(-2.0) and gains.loc["f2", "gain"] == pytest.approx(2.0)


# --- the workflow: which jobs a changed sweep value triggers (dry runs only) -----------------

SNAKEMAKE = [sys.executable, "-m", "snakemake", "-s", str(REPO / "Snakefile")]
TARGET = "results/figures/sweeps/potts.png"


def dry_run(workdir: Path, potts: str, ratios: str = "[]", *flags: str) -> str:
    overrides = (
        f'overrides=["experiment=smoke","experiment.sweeps.potts={potts}","experiment.sweeps.split_ratio={ratios}"]'
    )
    result = subprocess.run(
        [*SNAKEMAKE, "--directory", str(workdir), *(flags or ["-n"]), TARGET, "--config", overrides],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr[-3000:]
    return result.stdout + result.stderr


def planned_outputs(workdir: Path, potts: str) -> list[str]:
    """Output paths of the dry run's jobs, upstream first."""
    overrides = f'overrides=["experiment=smoke","experiment.sweeps.potts={potts}"]'
    result = subprocess.run(
        [*SNAKEMAKE, "--directory", str(workdir), "-n", TARGET, "--config", overrides],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr[-3000:]
    outputs = [o for line in re.findall(r"^\s+output: (.+)$", result.stdout, re.M) for o in line.split(", ")]
    stages = ["/data/", "/poses/", "/superpixels/", "/split/", "/propagated/", "/tables/", "/figures/"]
    return sorted(set(outputs), key=lambda o: next(i for i, stage in enumerate(stages) if stage in o))


def job_counts(text: str) -> dict[str, int]:
    stats = text.split("Job stats:")[1].split("total")[0]
    return {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\w+)\s+(\d+)$", stats, re.M)}


@pytest.mark.workflow
def test_changing_one_potts_value_reruns_only_its_runs(tmp_path):
    # stand-in outputs for every job of the sweep [0, 2.5], each newer than its inputs, so the
    # dry runs below see a finished sweep without computing one
    for age, output in enumerate(planned_outputs(tmp_path, "[0,2.5]")):
        path = tmp_path / output
        if "propagated" in output or "/data/" in output or "superpixels" in output:
            path.mkdir(parents=True, exist_ok=True)
        else:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text("stand-in")
        os.utime(path, (1_000_000 + age, 1_000_000 + age))
    dry_run(
        tmp_path, "[0,2.5]", "[]", "--touch", "-j1"
    )  # records Snakemake's metadata (params, code) for the stand-ins
    assert "Nothing to be done" in dry_run(tmp_path, "[0,2.5]")
    counts = job_counts(dry_run(tmp_path, "[0,5]"))  # 2.5 -> 5: one new run per method and sequence
    assert counts == {"propagate_projection": 2, "propagate_optical_flow": 2, "sweep_table": 1, "sweep_figure": 1}
    # another parameter's list does not touch the Potts sweep
    assert "Nothing to be done" in dry_run(tmp_path, "[0,2.5]", ratios="[0.25]")


def test_the_reading_names_the_best_value_and_whether_it_beats_the_default():
    from labelprop.studies.sweep_reading import parameter_reading

    summary = pd.DataFrame(
        [
            {
                "method": "ours",
                "protocol": "dense",
                "potts": b,
                "global": g,
                "mean_iou": m,
                "gain": d,
                **ci,
                "p_holm": p,
                "verdict_holm": v,
            }
            for b, g, m, d, ci, p, v in (
                (0.0, 90.0, 80.0, -2.0, {"gain_ci_low": -3.0, "gain_ci_high": -1.0}, 0.01, "does not hold"),
                (
                    2.5,
                    91.0,
                    82.0,
                    float("nan"),
                    {"gain_ci_low": float("nan"), "gain_ci_high": float("nan")},
                    float("nan"),
                    float("nan"),
                ),
                (5.0, 91.5, 83.0, 1.0, {"gain_ci_low": -0.5, "gain_ci_high": 2.5}, 0.4, "undecided"),
            )
        ]
    )
    lines = parameter_reading(summary, "potts", {"ours": 2.5})
    assert "| ours | dense | 2.5 | 91.00 | 82.00 | (the default) |  |  |" in lines
    assert "| ours | dense | 0 | 90.00 | 80.00 | -2.00 [-3.00, -1.00] | 0.01 | does not hold |" in lines
    assert lines[-1] == (
        "- ours, dense protocol: potts = 5 has the highest mean IoU, +1.00 [-0.50, +2.50] over the default; "
        "no value beats the default after Holm."
    )
    summary.loc[2, "verdict_holm"] = "holds"
    assert parameter_reading(summary, "potts", {"ours": 2.5})[-1].endswith("potts = 5 beats the default after Holm.")
    assert lines[0].startswith("**Potts weight b** (default potts = 2.5;")


def test_the_reading_states_the_floors_and_the_marked_oracle_with_intervals(tmp_path):
    from labelprop.studies.sweep_reading import bounds_lines

    table2 = tmp_path / "propagation_table2.csv"
    table2.write_text(
        "protocol,method,role,sequence,mean_iou,mean_iou_ci_low,mean_iou_ci_high\n"
        "dense,copy_nearest_keyframe,floor,mean,39.93,27.47,52.38\n"
        "dense,projection_refined,ours,mean,92.7,88.3,97.1\n"
        "dense,superpixel_oracle,ORACLE (ceiling; reads the ground truth),mean,90.29,87.45,93.14\n"
        "dense,superpixel_oracle,ORACLE (ceiling; reads the ground truth),a,1,1,1\n"
    )
    lines = bounds_lines(table2)
    assert "| copy_nearest_keyframe (floor) | dense | 39.93 [27.47, 52.38] |" in lines
    assert "| superpixel_oracle (ORACLE (ceiling; reads the ground truth)) | dense | 90.29 [87.45, 93.14] |" in lines
    assert not any("projection_refined" in line for line in lines) and len(lines) == 5
    assert bounds_lines(tmp_path / "missing.csv") == []

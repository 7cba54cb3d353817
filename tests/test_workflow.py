"""Smoke run of the whole workflow on the tiny experiment, in a temporary directory.

The run itself is the session fixture `smoke_run` (tests/conftest.py), shared with
tests/test_reproducible.py; tests here read it or dry-run against it, and copy it to change it.
"""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from conftest import run_snakemake

# every test of this file on one xdist worker (`make test` runs --dist loadgroup) with the shared run
pytestmark = pytest.mark.xdist_group("smoke")


def snakemake(workdir: Path, *args: str):
    return run_snakemake(workdir, *args)


@pytest.mark.workflow
def test_smoke_run_writes_table1(smoke_run):
    table = pd.read_csv(smoke_run / "results" / "tables" / "propagation_table1.csv")
    rows = table.set_index("sequence")
    assert list(rows.index) == ["hotel-umd", "dorm", "total"]
    assert rows.loc["hotel-umd", "frames"] == 8
    assert (rows.loc["hotel-umd", "kf_all"], rows.loc["hotel-umd", "kf_prop"], rows.loc["hotel-umd", "kf_eval"]) == (
        4,
        3,
        1,
    )
    assert rows.loc["hotel-umd", "paper_kf_all"] == 82
    assert rows.loc["total", "frames"] == 16
    markdown = (smoke_run / "results" / "tables" / "propagation_table1.md").read_text()
    assert "hotel-umd" in markdown and "paper_kf_prop" in markdown
    assert (smoke_run / "results" / "figures" / "frames" / "dorm.png").stat().st_size > 1000


@pytest.mark.workflow
def test_smoke_run_writes_table2_with_floors_the_oracle_intervals_and_error_sources(smoke_run):
    tables = smoke_run / "results" / "tables"
    table = pd.read_csv(tables / "propagation_table2.csv")
    assert list(dict.fromkeys(table.method)) == [
        "copy_previous_keyframe",
        "copy_nearest_keyframe",
        "projection_votes",
        "optical_flow",
        "projection_paper",
        "projection",
        "projection_refined",
        "projection_every_keyframe",
        "superpixel_oracle",
    ]
    assert table[table.method == "superpixel_oracle"]["role"].str.startswith("ORACLE").all()
    means = table[table.sequence == "mean"]
    assert len(means) == 18  # 9 methods x 2 protocols
    for metric in ("global", "average_per_class", "mean_iou"):
        assert (
            (means[f"{metric}_ci_low"] <= means[metric] + 1e-6) & (means[metric] <= means[f"{metric}_ci_high"] + 1e-6)
        ).all()
    dense = table[(table.protocol == "dense") & (table.sequence != "mean")]
    assert (dense["frames"] >= 2).all() and dense[["global_ci_low", "global_ci_high"]].notna().all().all()
    energy = table[table.method.isin(["projection", "projection_paper"])]["energy"]
    assert energy.notna().all() and (energy < 0).all()
    differences = pd.read_csv(tables / "propagation_table2_differences.csv")
    assert {"projection_paper - optical_flow", "projection_refined - superpixel_oracle"} <= set(
        differences["difference"]
    )
    claims = differences[differences["family_tests"].notna()]
    assert (claims["sequence"] == "mean").all() and (claims["family_tests"] == len(claims)).all()
    assert "Differences of the mean rows" in (tables / "propagation_table2.md").read_text()
    errors = pd.read_csv(tables / "propagation_table2_errors.csv")
    causes = [c for c in errors.columns if c.endswith("(%)")]
    assert len(causes) == 4 and np.allclose(errors[causes].sum(axis=1), errors["error"], atol=0.02)
    assert set(errors.method) == {"projection_paper", "projection", "projection_refined", "projection_every_keyframe"}


@pytest.mark.workflow
def test_smoke_run_writes_table3_its_tests_and_reading_over_two_seeds(smoke_run):
    tables = smoke_run / "results" / "tables"
    table = pd.read_csv(tables / "propagation_table3.csv").set_index("train_set")
    runs = pd.read_csv(tables / "propagation_table3_runs.csv")
    assert list(table.index) == [
        "floor: most frequent class",
        "GT",
        "Prop-small",
        "Prop-large",
        "GT+Prop-small",
        "GT+Prop-large",
        "ceiling (ORACLE): annotations at the network's resolution",
    ]
    assert table.iloc[-1]["iou"] > table.iloc[0]["iou"]
    table = table.iloc[1:-1]
    assert (table.seeds == 2).all() and (table.equal_seeds == 2).all()
    assert len(runs) == 2 * 5 * 2 and sorted(set(runs.seed)) == [0, 1] and set(runs.schedule) == {"paper", "equal"}
    gt = runs[(runs.train_set == "GT") & (runs.schedule == "paper")]["global"]
    assert table.loc["GT", "global"] == pytest.approx(gt.mean(), abs=0.02)
    assert table.loc["GT", "global_std"] == pytest.approx(gt.std(ddof=1), abs=0.02)
    assert (
        "Seeds GT+Prop-large wins, same seed against same seed: global"
        in (tables / "propagation_table3.md").read_text()
    )
    tests = pd.read_csv(tables / "propagation_table3_tests.csv")
    assert (
        len(tests) == 2 * 3 * 3
        and (tests.seeds == 2).all()
        and set(tests.verdict) <= {"holds", "does not hold", "undecided"}
    )
    reading = (tables / "propagation_table3_reading.md").read_text()
    assert all(f"{claim} (paper 1's schedule, 2 seeds)" in reading for claim in set(tests.claim))


@pytest.mark.workflow
def test_second_run_has_nothing_to_do(smoke_run):
    result = snakemake(smoke_run, "all", "--config", 'overrides=["experiment=smoke"]', "--dry-run")
    assert result.returncode == 0, result.stderr[-4000:]
    assert "Nothing to be done" in result.stdout + result.stderr


def planned_jobs(dry_run_output: str) -> dict[str, int]:
    """Rule name -> job count from the 'Job stats' table of a dry run."""
    table = dry_run_output.split("Job stats:")[1].split("total")[0]
    rows = (line.split() for line in table.splitlines())
    return {row[0]: int(row[1]) for row in rows if len(row) == 2 and row[1].isdigit()}


@pytest.mark.workflow
def test_changed_split_seed_reruns_only_what_depends_on_it(smoke_run):
    result = snakemake(smoke_run, "all", "--config", 'overrides=["experiment=smoke","split.seed=7"]', "--dry-run")
    assert result.returncode == 0, result.stderr[-4000:]
    jobs = planned_jobs(result.stdout)
    assert jobs["split"] == 2 and "propagation_table1" in jobs
    assert "ingest" not in jobs and "superpixels" not in jobs and "poses_gt" not in jobs


@pytest.mark.workflow
def test_an_edited_annotation_setting_renders_nothing_and_reruns_no_superpixels_or_poses(smoke_run):
    """Synthetic scenes are rendered without annotations and annotated by ingest: editing
    dataset.annotation re-annotates the keyframes (ingest) and reruns what reads labels, never the
    render, the superpixels or the poses, which read the frames only."""
    override = "dataset.annotation.skip_small=0.9"
    result = snakemake(smoke_run, "all", "--config", f'overrides=["experiment=smoke","{override}"]', "--dry-run")
    assert result.returncode == 0, result.stderr[-4000:]
    jobs = planned_jobs(result.stdout)
    sequences = len(list(smoke_run.glob("results/data/synthetic-frames/*")))  # paper 1's and paper 2's
    assert sequences and jobs["ingest"] == sequences and jobs["split"] and "propagation_table2" in jobs
    assert not {"render", "superpixels", "poses_gt", "poses_estimate"} & set(jobs)


@pytest.mark.workflow
def test_changed_split_ratio_reruns_only_that_ratios_jobs(smoke_run):
    cached = sorted(smoke_run.glob("results/*/*/split/0.75.json"))
    assert cached, "the smoke run splits at the default ratio 0.75"
    targets = [str(p.relative_to(smoke_run)) for p in cached] + ["all"]
    result = snakemake(smoke_run, *targets, "--config", 'overrides=["experiment=smoke","split.ratio=0.5"]', "--dry-run")
    assert result.returncode == 0, result.stderr[-4000:]
    jobs = planned_jobs(result.stdout)
    assert jobs["split"] == len(cached)  # the new ratio's splits, one per sequence
    planned = re.findall(r"^\s+output: (.+)$", result.stdout, re.M)
    assert not [o for o in planned if "/split/0.75.json" in o], "the cached ratio's splits must stay"
    assert all("/split/0.5.json" in o for o in planned if "/split/" in o)
    assert "ingest" not in jobs and "superpixels" not in jobs


@pytest.mark.workflow
@pytest.mark.parametrize(
    "overrides, methods",
    [
        (
            ["optical_flow.dis_preset=fast", "projection_refined.vote_weight=0.5"],
            {"optical_flow", "projection_refined", "projection_every_keyframe"},
        ),
        (
            ["crf.band_px=2"],
            {"projection", "projection_paper", "projection_refined", "projection_every_keyframe", "optical_flow"},
        ),
        (["every_keyframe.max_keyframes=3"], {"projection_every_keyframe"}),
    ],
)
def test_an_edited_propagation_group_reruns_only_the_methods_that_read_it(smoke_run, overrides, methods):
    """Rules pass whole groups (labelprop.propagation.config_groups.GROUPS_READ): the methods that read
    an edited group rerun, under the same variant names; projection_votes reads no crf, and the
    floors and the oracle read none of these groups."""
    listed = ",".join(f'"{o}"' for o in ["experiment=smoke", *overrides])
    result = snakemake(smoke_run, "all", "--config", f"overrides=[{listed}]", "--dry-run")
    assert result.returncode == 0, result.stderr[-4000:]
    planned = re.findall(r"^\s+output: (.+)$", result.stdout, re.M)
    rerun = {o.split("/propagated/")[1].split("/")[0] for o in planned if "/propagated/" in o}
    assert rerun == methods
    assert "ingest" not in planned_jobs(result.stdout) and "superpixels" not in planned_jobs(result.stdout)


@pytest.mark.workflow
def test_an_edited_evaluation_setting_predicts_again_but_trains_nothing(smoke_run):
    """segnet_evaluate passes segnet.evaluation and segnet.compute whole; training reads neither
    evaluation group, so no model is retrained."""
    override = "segnet.evaluation.batch_size=3"
    result = snakemake(smoke_run, "all", "--config", f'overrides=["experiment=smoke","{override}"]', "--dry-run")
    assert result.returncode == 0, result.stderr[-4000:]
    jobs = planned_jobs(result.stdout)
    # every model of the smoke (five sets, two seeds) predicts again
    assert jobs["segnet_evaluate"] == 10 and "segnet_train" not in jobs and "segnet_trainsets" not in jobs


@pytest.mark.workflow
def test_an_added_seed_trains_only_its_own_models(smoke_run):
    result = snakemake(
        smoke_run, "all", "--config", 'overrides=["experiment=smoke","segnet.schedule.seeds=[0,1,2]"]', "--dry-run"
    )
    assert result.returncode == 0, result.stderr[-4000:]
    jobs = planned_jobs(result.stdout)
    # five sets; the smoke's two schedules train equally long, so one model serves both
    assert jobs["segnet_train"] == 5 and jobs["segnet_evaluate"] == 5 and jobs["propagation_table3"] == 1
    assert "segnet_trainsets" not in jobs and "figure_segnet" not in jobs
    assert "results/segnet/gt/it20/seed2/model.pt" in result.stdout and "seed0/model.pt" not in result.stdout


@pytest.mark.workflow
def test_a_changed_equal_budget_trains_only_the_models_it_names(smoke_run):
    """equal_iterations 30: every set at 30 iterations is new (two seeds each); the paper's
    schedule (20 iterations in the smoke) keeps its models."""
    result = snakemake(
        smoke_run,
        "all",
        "--config",
        'overrides=["experiment=smoke","segnet.schedule.equal_iterations=30"]',
        "--dry-run",
    )
    assert result.returncode == 0, result.stderr[-4000:]
    jobs = planned_jobs(result.stdout)
    assert jobs["segnet_train"] == 10 and jobs["propagation_table3"] == 1 and "figure_segnet" not in jobs
    outputs = [line for line in result.stdout.splitlines() if line.strip().startswith("output:")]
    assert any("results/segnet/gt+prop-large/it30/seed1/model.pt" in line for line in outputs)
    assert not any("/it20/" in line for line in outputs)  # the paper's schedule's models are kept


@pytest.mark.workflow
def test_unknown_config_key_fails_before_any_job(tmp_path):
    result = snakemake(tmp_path, "all", "--config", 'overrides=["experiment=smoke","dataset.sed=3"]')
    assert result.returncode != 0
    assert "dataset.sed" in result.stderr + result.stdout
    assert not (tmp_path / "results").exists()


@pytest.mark.workflow
def test_nyu_protocol_trains_one_classifier_for_every_scene(smoke_run, tmp_path):
    """Paper 2's protocol on a labelled set in NYU's formats: Table 2's headline column is its
    held-out test images and the scene maps are relabelled by the NYU-trained SVM."""
    from nyu_files import write_room_set

    workdir = tmp_path / "workflow"  # a copy: the other tests expect the smoke run unchanged
    shutil.copytree(smoke_run, workdir, symlinks=True)
    mat, splits = write_room_set(tmp_path, 6)
    overrides = (
        'overrides=["experiment=smoke","mapping.classifier.protocol=nyu_labelled",'
        f'"mapping.classifier.nyu_labelled_mat={mat}","mapping.classifier.nyu_splits_mat={splits}",'
        '"mapping.classifier.calibration_folds=2"]'
    )
    planned = snakemake(workdir, "mapping_table2", "--config", overrides, "--dry-run")
    assert planned.returncode == 0, planned.stderr[-4000:]
    jobs = planned_jobs(planned.stdout)
    assert jobs["mapping_nyu_features"] == 1 and jobs["mapping_nyu_classifier"] == 1 and jobs["mapping_map"] == 1
    assert "mapping_classifier" not in jobs and "mapping_features" not in jobs
    result = snakemake(workdir, "mapping_table2", "--config", overrides)
    assert result.returncode == 0, result.stderr[-4000:]
    metrics = json.loads((workdir / "results" / "nyu_labelled" / "test_metrics.json").read_text())
    assert (metrics["train_images"], metrics["test_images"]) == (4, 2)
    table = pd.read_csv(workdir / "results" / "tables" / "mapping_table2.csv").set_index("class")
    confusion = np.asarray(metrics["confusion"])
    assert table.loc["per-pixel", "ours"] == pytest.approx(
        100 * np.trace(confusion[1:, 1:]) / confusion[1:].sum(), abs=0.05
    )  # the csv rounds to 0.1
    assert "ours_scene1" in table.columns
    assert "2 test images" in (workdir / "results" / "tables" / "mapping_table2.md").read_text()


@pytest.mark.workflow
def test_mapping_ablation_cells_match_table3_and_each_switch_reruns_only_its_cells(smoke_run, tmp_path):
    """experiment.mapping_ablation on the smoke run: only the ablation's jobs run; its paper
    cells are Table 3's two maps; a CRF weight reruns only the CRF cells, transfer's c only the
    transferred evidence and its cells."""
    workdir = tmp_path / "workflow"  # a copy: the other tests expect the smoke run unchanged
    shutil.copytree(smoke_run, workdir, symlinks=True)
    switch = '"experiment=smoke","experiment.mapping_ablation=true"'
    result = snakemake(workdir, "all", "--config", f"overrides=[{switch}]")
    assert result.returncode == 0, result.stderr[-4000:]
    jobs = planned_jobs(result.stdout + result.stderr)
    assert jobs["mapping_evidence"] == 8 and jobs["mapping_cell"] == 23 and jobs["mapping_table3_ablation"] == 1
    assert "mapping_map" not in jobs and "segmentation_consistent" not in jobs
    tables = workdir / "results" / "tables"
    cells = pd.read_csv(tables / "mapping_table3_ablation.csv").set_index(["segments", "scores", "fusion"])
    table3 = pd.read_csv(tables / "mapping_table3.csv").set_index("scene")
    assert cells.loc[("independent", "svm", "vote"), "scene1"] == pytest.approx(
        table3.loc["scene1", "baseline"], abs=1e-3
    )
    assert cells.loc[("consistent", "transferred", "crf_geometric"), "scene1"] == pytest.approx(
        table3.loc["scene1", "ours"], abs=1e-3
    )
    assert (
        cells.loc[("consistent", "oracle", "vote"), "scene1"]
        >= cells["scene1"].drop(index=[c for c in cells.index if c[1] == "oracle"]).max()
    )
    assert cells.loc[("consistent", "oracle", "vote"), "scene1"] == pytest.approx(
        table3.loc["scene1", "ceiling_oracle"], abs=1e-3
    )  # Table 3's ceiling is the ablation's oracle cell
    assert len(pd.read_csv(tables / "mapping_table3_ablation_tests.csv")) == 9

    crf = snakemake(
        workdir, "all", "--config", f'overrides=[{switch},"mapping.crf.smoothness_weight=2.0"]', "--dry-run"
    )
    jobs = planned_jobs(crf.stdout)
    assert jobs["mapping_cell"] == 15 and "mapping_evidence" not in jobs  # 5 scored evidences x 3 unaries
    transfer = snakemake(workdir, "all", "--config", f'overrides=[{switch},"mapping.transfer.c=0.3"]', "--dry-run")
    jobs = planned_jobs(transfer.stdout)
    assert jobs["mapping_evidence"] == 2 and jobs["mapping_cell"] == 8  # consistent and nocarry, 4 fusions each

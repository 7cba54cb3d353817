"""Training to convergence (segnet.stopping): the stopping rule on known sequences of checks, the
validation scores against a hand count, resuming a run that validates, and Table III's single
"converged" schedule."""

from dataclasses import replace

import numpy as np
import pandas as pd
import pytest
import torch
from torch import nn

from labelprop.config.locations import ConfigError
from labelprop.config.segnet import ComputeConfig, NetworkConfig, ScheduleConfig, StoppingConfig, TrainingConfig
from labelprop.evaluation.table3 import claim_tests, runs_table, segnet_table, stopped_at
from labelprop.evaluation.table3_reading import reading_markdown
from labelprop.io.images import write_color, write_label
from labelprop.nets.data import LabelledImages, Sample
from labelprop.nets.early_stopping import EarlyStopping, validation_scores
from labelprop.nets.planned import planned_runs, schedules
from labelprop.nets.training import TrainRun, train_segnet

TINY = TrainRun(
    NetworkConfig(widths=[4, 8], convs=[1, 1]),
    TrainingConfig(batch_size=2, lr=0.01, lr_schedule="constant", weight_decay=0.0, checkpoint_every=3),
    ComputeConfig(device="cpu", num_threads=1),
    seed=0,
)


def test_stops_after_patience_checks_without_a_better_iou_and_keeps_the_best_weights():
    model = nn.Linear(1, 1, bias=False)
    stopper = EarlyStopping(StoppingConfig(validate_every=10, patience=2, criterion="iou"))
    decisions = []
    for done, iou in ((10, 5.0), (20, 9.0), (30, 8.0), (40, 9.0), (50, 12.0)):
        with torch.no_grad():
            model.weight.fill_(float(done))
        decisions.append(stopper.check(done, {"loss": 1.0, "iou": iou}, model))
        if decisions[-1]:
            break
    # 9.0 at 40 is no improvement over 9.0 at 20: the second check without one stops training at 40
    assert decisions == [False, False, False, True] and stopper.best_iteration == 20
    stopper.restore_best(model)
    assert float(model.weight.detach()) == 20.0


def test_the_loss_criterion_wants_lower_and_min_improvement_is_a_margin():
    stopper = EarlyStopping(StoppingConfig(validate_every=1, patience=1, criterion="loss", min_improvement=0.1))
    model = nn.Linear(1, 1)
    assert not stopper.check(1, {"loss": 2.0, "iou": 0.0}, model)
    assert stopper.check(2, {"loss": 1.95, "iou": 50.0}, model)  # below 2.0 by less than the margin
    assert stopper.best_iteration == 1 and stopper.best_value == 2.0


def test_an_unknown_criterion_is_refused():
    with pytest.raises(ValueError, match="criterion"):
        EarlyStopping(StoppingConfig(validate_every=1, criterion="accuracy")).check(1, {"loss": 1.0}, nn.Linear(1, 1))


@pytest.fixture
def halves(tmp_path):
    """Two 8x4 frames: the left half class 1, the right half class 2."""
    samples = []
    for i in range(2):
        label = np.ones((4, 8), np.uint8)
        label[:, 4:] = 2
        write_color(tmp_path / f"{i}.png", np.where(label[..., None] == 2, 220, 30).astype(np.uint8).repeat(3, 2))
        write_label(tmp_path / f"{i}_l.png", label)
        samples.append(Sample(str(tmp_path / f"{i}.png"), str(tmp_path / f"{i}_l.png"), "v", str(i), "gt"))
    return LabelledImages(samples, size=(8, 4), n_classes=3)


class Constant(nn.Module):
    """Logits that call every pixel class 1 with probability p (class 2 gets the rest)."""

    def __init__(self, p: float):
        super().__init__()
        self.logits = torch.tensor([-30.0, float(np.log(p)), float(np.log(1 - p))])

    def forward(self, x):
        return self.logits.view(1, 3, 1, 1).expand(x.shape[0], 3, x.shape[2], x.shape[3])


def test_validation_scores_by_hand(halves):
    """Every pixel called class 1 with p = 0.8: half the pixels right. Loss with class weights
    (1, 3): (16 x 1 x -ln 0.8 + 16 x 3 x -ln 0.2) / (16 + 48); IoU: class 1 1/2, class 2 0."""
    measured = validation_scores(Constant(0.8), halves, torch.tensor([0.0, 1.0, 3.0]), batch_size=1)
    expected = (16 * -np.log(0.8) + 48 * -np.log(0.2)) / 64
    assert measured["loss"] == pytest.approx(expected, rel=1e-5)
    assert measured["iou"] == pytest.approx(25.0)
    # the batch size does not change them
    assert validation_scores(Constant(0.8), halves, torch.tensor([0.0, 1.0, 3.0]), batch_size=2) == pytest.approx(
        measured
    )


def _validating(**stopping) -> TrainRun:
    return replace(TINY, stopping=StoppingConfig(**{"validate_every": 2, "patience": 2, **stopping}))


def test_training_stops_early_keeps_its_best_check_and_resumes_to_the_same_weights(halves, tmp_path):
    weights = np.array([0.0, 1.0, 1.0])
    run = _validating(patience=1, min_improvement=1000.0)  # nothing beats the first check: stop at the second
    result = train_segnet(halves, weights, run, iterations=20, progress=False, validation=halves)
    assert [done for done, _ in result.validation] == [2, 4] and result.best_iteration == 2 and len(result.losses) == 4
    straight = train_segnet(halves, weights, _validating(), iterations=8, progress=False, validation=halves)
    ckpt = tmp_path / "ckpt"
    train_segnet(
        halves, weights, _validating(), 8, checkpoint_dir=ckpt, progress=False, stop_after=3, validation=halves
    )
    resumed = train_segnet(halves, weights, _validating(), 8, checkpoint_dir=ckpt, progress=False, validation=halves)
    assert resumed.resumed_from == 3 and resumed.validation == straight.validation
    assert resumed.best_iteration == straight.best_iteration
    for p, q in zip(straight.model.state_dict().values(), resumed.model.state_dict().values()):
        assert torch.equal(p, q)
    with pytest.raises(ValueError, match="validation frames"):
        train_segnet(halves, weights, _validating(), 2, progress=False)


def test_a_converged_run_has_one_schedule_and_every_model_its_cap():
    stopping = StoppingConfig(validate_every=50, max_iterations=700)
    schedule = ScheduleConfig(seeds=[0, 1], trainsets=["gt", "gt+prop-large"])
    assert schedules(schedule) == ["paper", "equal"] and schedules(schedule, stopping) == ["converged"]
    runs = planned_runs(schedule, stopping)
    assert {(r["schedule"], r["iterations"]) for r in runs} == {("converged", 700)} and len(runs) == 4


def test_stopped_at_reads_the_best_check_of_the_criterion():
    losses = pd.DataFrame(
        {
            "iteration": [1, 2, 3, 4],
            "loss": [3.0, 2.0, 1.0, 0.5],
            "validation_loss": [np.nan, 1.0, np.nan, 2.0],
            "validation_iou": [np.nan, 10.0, np.nan, 30.0],
        }
    )
    assert stopped_at(losses, "loss") == 2 and stopped_at(losses, "iou") == 4


def test_table3_of_a_converged_run_reports_where_the_seeds_stopped():
    planned = planned_runs(ScheduleConfig(seeds=[0, 1, 2], trainsets=["gt", "gt+prop-large"]), StoppingConfig(50))
    gains = {0: 1.0, 1: 3.0, 2: 2.0}
    scores = {
        (r["trainset"], r["iterations"], r["seed"]): {
            m: (0.3 + (gains[r["seed"]] / 100 if r["trainset"] == "gt+prop-large" else 0.0))
            for m in ("global", "per_class", "iou")
        }
        for r in planned
    }
    stopped = {model: 100 * (model[2] + 1) for model in scores}
    runs = runs_table(planned, scores, stopped)
    sizes = {"GT": {"images": 12, "gt_images": 12, "prop_images": 0}}
    sizes["GT+Prop-large"] = {"images": 144, "gt_images": 12, "prop_images": 132}
    table = segnet_table(runs, sizes).set_index("train_set")
    assert table.loc["GT", "stopped_iterations"] == 200 and table.loc["GT", "iterations"] == 2000
    assert "equal_iou" not in table
    tests = claim_tests(runs)
    assert set(tests["schedule"]) == {"converged"} and (tests["family_tests"] == 3).all()
    assert tests.set_index("metric").loc["iou", "mean_gain"] == pytest.approx(2.0)
    reading = reading_markdown(table.reset_index(), tests, ScheduleConfig(seeds=[0, 1, 2]))
    assert "| GT | 12 (1.0x) |" in reading and "200 (at most 2000)" in reading
    assert "trained to convergence, 3 seeds" in reading and "3 tests (1 claim x 3 metrics)" in reading
    assert "Every model trained until its score on the validation sequences stopped improving" in reading
    # runs trained for a fixed count keep their columns: no stopped column
    assert "stopped" not in runs_table(planned, scores)


def test_stopping_without_a_validation_sequence_is_a_config_error():
    from labelprop.config.compose import compose_config

    with pytest.raises(ConfigError, match="role validation"):
        compose_config(["experiment=smoke", "segnet.stopping.validate_every=10"])
    assert compose_config(["experiment=table3_power"])["segnet"]["stopping"]["validate_every"] == 50


def test_the_table3_power_experiment_plans_table3_and_what_it_reads_only(tmp_path):
    """experiment=table3_power (table3_only): `all` plans Table III's 32 models, the propagation
    of the four training sequences that the Prop sets read, and no Table II, optical-flow,
    calibration, realism or review-page job; every training job reads the two validation stores."""
    import subprocess
    import sys
    from pathlib import Path

    repo = Path(__file__).resolve().parents[1]
    result = subprocess.run(
        [sys.executable, "-m", "snakemake", "-s", str(repo / "Snakefile"), "--directory", str(tmp_path), "-n"]
        + ["--quiet", "rules", "all", "--config", 'overrides=["experiment=table3_power"]'],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr[-3000:]
    counts = {}
    for line in result.stdout.splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[1].isdigit():
            counts[parts[0]] = int(parts[1])
    assert counts["segnet_train"] == 32 and counts["segnet_evaluate"] == 32 and counts["propagation_table3"] == 1
    assert counts["propagate_projection"] == 4 and counts["render"] == 10
    assert not {"propagation_table2", "propagate_optical_flow", "calibration_table", "viewer", "realism_table"} & set(
        counts
    )

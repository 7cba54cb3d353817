"""Table III from SegNet scores, its paired tests and its reading (what the Fig. 6 figure shows:
tests/test_figures_content.py)."""

import math
from dataclasses import replace

import numpy as np
import pandas as pd
import pytest

from labelprop.config.segnet import ScheduleConfig
from labelprop.evaluation.paired import claim_verdict, p_text, paired_t
from labelprop.evaluation.table3 import (
    CEILING,
    FLOOR,
    claim_tests,
    gain_over_gt,
    majority_floor,
    resolution_ceiling,
    runs_table,
    segnet_table,
)
from labelprop.evaluation.table3_reading import budget_line, reading_markdown
from labelprop.nets.planned import iterations_for, planned_runs, unique_models


def test_paired_t_matches_the_hand_computed_case():
    """Gains 1, 2, 3: mean 2, sd 1, t = 2 / (1 / sqrt 3) = 3.4641 on 2 degrees of freedom, where
    the t distribution has the closed form p = 1 - t / sqrt(2 + t^2) = 0.07418 and the 97.5 %
    quantile solves t / sqrt(2 + t^2) = 0.95: t = sqrt(1.805 / 0.0975) = 4.3027."""
    result = paired_t(np.array([11.0, 12.0, 13.0]), np.array([10.0, 10.0, 10.0]))
    t = 2.0 * math.sqrt(3.0)
    assert result["n"] == 3 and result["mean_gain"] == pytest.approx(2.0) and result["t"] == pytest.approx(t)
    assert result["p_value"] == pytest.approx(1.0 - t / math.sqrt(2.0 + t * t), rel=1e-9)
    half = math.sqrt(1.805 / 0.0975) / math.sqrt(3.0)
    assert (result["ci_low"], result["ci_high"]) == pytest.approx((2.0 - half, 2.0 + half), rel=1e-6)
    assert claim_verdict(result["mean_gain"], result["p_value"]) == "undecided"


def test_paired_t_verdicts_and_degenerate_cases():
    assert (
        claim_verdict(**{k: paired_t([5, 6, 7, 8, 9], [1, 1, 2, 2, 3])[k] for k in ("mean_gain", "p_value")}) == "holds"
    )
    worse = paired_t([1, 1, 2, 2, 3], [5, 6, 7, 8, 9])
    assert (
        worse["mean_gain"] < 0
        and worse["p_value"] < 0.05
        and claim_verdict(worse["mean_gain"], worse["p_value"]) == "does not hold"
    )
    # equal gains have no spread: with few seeds they decide nothing, from five on they hold
    same = paired_t([3, 3, 3], [1, 1, 1])
    assert math.isnan(same["p_value"]) and same["ci_low"] == same["ci_high"] == 2.0
    assert claim_verdict(same["mean_gain"], same["p_value"]) == "undecided"
    assert paired_t([3] * 5, [1] * 5)["p_value"] == 0.0
    assert p_text(same["p_value"]).startswith("no p-value") and p_text(0.0356) == "p = 0.036"
    assert paired_t([1, 2], [1, 2])["p_value"] == 1.0
    one = paired_t([1.0], [0.0])
    assert (
        one["n"] == 1 and math.isnan(one["p_value"]) and claim_verdict(one["mean_gain"], one["p_value"]) == "undecided"
    )


def _scores(g, i):
    return {"global": g, "per_class": 0.5, "iou": i}


SETTINGS = ScheduleConfig(
    seeds=[0, 1, 2],
    trainsets=["gt", "prop-small", "gt+prop-large"],
    iterations_small=40,
    iterations_large=50,
    equal_iterations=40,
)


def test_planned_runs_share_the_models_both_schedules_train_alike():
    runs = planned_runs(SETTINGS)
    assert len(runs) == 2 * 3 * 3
    models = unique_models(runs)
    # GT and Prop-small train 40 iterations under both schedules: one model each per seed
    assert len(models) == 3 * 3 + 3 and ("gt+prop-large", 40, 2) in models and ("gt+prop-large", 50, 2) in models
    assert planned_runs(replace(SETTINGS, equal_iterations=None))[-1]["schedule"] == "paper"
    assert len(unique_models(planned_runs(replace(SETTINGS, equal_iterations=None)))) == 9


def example_runs():
    """GT+Prop-large gains 10, -4, 12 global and 2, 2.5, 2 IoU under the paper's schedule; under
    the equal budget its IoU gains are 0, 1, -1."""
    scores = {}
    for seed, (g, i) in enumerate(((0.60, 0.30), (0.64, 0.30), (0.62, 0.33))):
        scores[("gt", 40, seed)] = _scores(g, i)
        scores[("prop-small", 40, seed)] = _scores(0.6, 0.3)
    for seed, (g, i) in enumerate(((0.70, 0.32), (0.60, 0.325), (0.74, 0.35))):
        scores[("gt+prop-large", 50, seed)] = _scores(g, i)
    for seed, (g, i) in enumerate(((0.61, 0.30), (0.64, 0.31), (0.62, 0.32))):
        scores[("gt+prop-large", 40, seed)] = _scores(g, i)
    return runs_table(planned_runs(SETTINGS), scores)


SIZES = {
    "GT": {"images": 10, "gt_images": 10, "prop_images": 0},
    "Prop-small": {"images": 10, "gt_images": 0, "prop_images": 10},
    "GT+Prop-large": {"images": 90, "gt_images": 10, "prop_images": 80},
}


def test_table3_puts_both_schedules_and_the_paper_beside_ours():
    runs = example_runs()
    assert len(runs) == 18 and set(runs.schedule) == {"paper", "equal"}
    table = segnet_table(runs, SIZES)
    assert list(table.train_set) == ["GT", "Prop-small", "GT+Prop-large"] and list(table.seeds) == [3, 3, 3]
    assert table.loc[0, "global"] == pytest.approx(62.0) and table.loc[0, "global_std"] == pytest.approx(2.0)
    assert table.loc[1, "per_class_std"] == pytest.approx(0.0)
    assert list(table.iterations) == [40, 40, 50] and list(table.equal_iterations) == [40, 40, 40]
    assert table.loc[2, "equal_iou"] == pytest.approx(31.0) and table.loc[2, "iou"] == pytest.approx(33.5 - 1 / 3)
    assert table.loc[2, "images_per_gt"] == pytest.approx(9.0) and table.loc[2, "paper_images_per_gt"] == pytest.approx(
        2687 / 199
    )
    assert (
        table.loc[0, "paper_global"] == 65.1
        and table.loc[2, "paper_iou"] == 41.7
        and table.loc[2, "paper_images"] == 2687
    )
    gain = gain_over_gt(table, runs)
    assert gain["global"] == pytest.approx(6.0) and gain["iou"] == pytest.approx(6.5 / 3)
    assert gain["paired_global"] == pytest.approx([10.0, -4.0, 12.0]) and gain["wins_global"] == 2
    assert (
        gain["paired_iou"] == pytest.approx([2.0, 2.5, 2.0]) and gain["wins_iou"] == 3 and gain["wins_per_class"] == 0
    )
    assert gain["paper_global"] == pytest.approx(5.7) and gain["paper_iou"] == pytest.approx(5.3)


def test_claim_tests_pair_seeds_within_each_schedule():
    tests = claim_tests(example_runs()).set_index(["schedule", "claim", "metric"])
    # Prop-large and GT+Prop-small are not trained here: one claim remains, per schedule and metric
    assert len(tests) == 2 * 1 * 3
    paper_iou = tests.loc[("paper", "GT+Prop-large beats GT", "iou")]
    assert (
        paper_iou["mean_gain"] == pytest.approx(6.5 / 3)
        and paper_iou["p_value"] < 0.05
        and paper_iou["verdict"] == "holds"
    )
    assert paper_iou["paper_gain"] == pytest.approx(41.7 - 36.4) and paper_iou["seeds"] == 3
    equal_iou = tests.loc[("equal", "GT+Prop-large beats GT", "iou")]
    assert equal_iou["mean_gain"] == pytest.approx(0.0) and equal_iou["verdict"] == "undecided"
    assert tests.loc[("paper", "GT+Prop-large beats GT", "global"), "mean_gain"] == pytest.approx(6.0)
    line = budget_line(claim_tests(example_runs()))
    assert "in mean IoU under paper 1's schedule only (undecided with equal budgets)" in line
    assert "in global under neither schedule" in line


def test_the_floor_predicts_the_most_frequent_training_class():
    # training pixels: class 0 (unknown) most, then class 2; test truth: 30 of class 1, 10 of class 2
    floor = majority_floor(np.array([1000, 5, 50]), np.array([7, 30, 10]))
    assert floor["class"] == 2 and floor["global"] == pytest.approx(25.0)
    assert floor["per_class"] == pytest.approx(50.0) and floor["iou"] == pytest.approx(12.5)
    table = segnet_table(example_runs(), SIZES, floor)
    assert (
        table.loc[0, "train_set"] == FLOOR
        and table.loc[0, "equal_global"] == pytest.approx(25.0)
        and pd.isna(table.loc[0, "images"])
    )


def test_the_ceiling_loses_what_the_network_resolution_cannot_hold():
    """An 8x8 annotation: class 1 everywhere but a one-pixel column of class 2. At 4x4 (nearest)
    the column is kept or dropped whole; here it is dropped, so class 2 is all wrong."""
    truth = np.ones((8, 8), np.uint8)
    truth[:, 3] = 2
    ceiling = resolution_ceiling([truth], (4, 4), 3)
    assert ceiling["global"] == pytest.approx(100 * 56 / 64) and ceiling["per_class"] == pytest.approx(50.0)
    assert ceiling["iou"] == pytest.approx(100 * (56 / 64) / 2)
    assert resolution_ceiling([truth], (8, 8), 3)["iou"] == pytest.approx(100.0)
    table = segnet_table(example_runs(), SIZES, None, ceiling)
    assert table.iloc[-1]["train_set"] == CEILING and table.iloc[-1]["equal_iou"] == pytest.approx(ceiling["iou"])


def test_reading_states_every_claim_with_its_verdict():
    runs = example_runs()
    text = reading_markdown(segnet_table(runs, SIZES), claim_tests(runs), SETTINGS)
    assert "3 seeds (0, 1, 2" in text and "| GT+Prop-large | 90 (9.0x) | 2687 (13.5x) | 50 |" in text
    assert "GT+Prop-large beats GT (paper 1's schedule, 3 seeds): global +6.0" in text
    assert (
        "mean IoU +2.2 [+1.4, +2.9] (p = 0.0059, Holm p = 0.035; detectable 2.3, paper +5.3)" in text
        and "**holds**" not in text.split("equal budget, 3 seeds")[1].split("\n")[0]
    )


def test_iterations_follow_the_paper_split_between_small_and_large_sets():
    settings = ScheduleConfig(iterations_small=40000, iterations_large=50000, equal_iterations=40000)
    assert [
        iterations_for(t, settings) for t in ("gt", "prop-small", "gt+prop-small", "prop-large", "gt+prop-large")
    ] == [40000] * 3 + [50000] * 2
    assert iterations_for("prop-large", settings, "equal") == 40000
    with pytest.raises(ValueError, match="unknown training set"):
        iterations_for("everything", settings)
    with pytest.raises(ValueError, match="unknown training schedule"):
        iterations_for("gt", settings, "longest")

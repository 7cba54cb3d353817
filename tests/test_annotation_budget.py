"""The annotation budget curve (labelprop.studies.annotation_budget, budget_table): keyframe choices, the
scoring of the labelled video on a tiny synthetic sequence, and the table's reading of how
many keyframes uniform spacing needs for the same mean IoU."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from conftest import smoke_config
from labelprop.classes import ClassSet
from labelprop.io.superpixel_files import read_superpixels
from labelprop.propagation.config_groups import method_settings
from labelprop.propagation.table2_runs import OURS
from labelprop.studies.annotation_budget import AnnotatedFrames, budget_points, keyframe_choices, uniform_keyframes
from labelprop.studies.annotation_budget_files import read_points, write_points
from labelprop.studies.annotation_budget_table import budget_records, budget_table, reading, uniform_need
from labelprop.superpixels.segment_sequence import segment_sequence


def test_uniform_keyframes_sit_in_the_middle_of_equal_shares():
    ids = [f"{i:02d}" for i in range(10)]
    assert uniform_keyframes(ids, 1) == ["05"] and uniform_keyframes(ids, 2) == ["02", "07"]
    assert uniform_keyframes(ids, 5) == ["01", "03", "05", "07", "09"] and len(uniform_keyframes(ids, 20)) == 10


def test_suggested_budgets_are_nested_and_in_sequence_order(synthetic_store):
    choices = keyframe_choices("suggested", synthetic_store, synthetic_store.poses_gt(), [1, 2, 3])
    assert [len(k) for k in choices.values()] == [1, 2, 3]
    assert set(choices[1]) <= set(choices[2]) <= set(choices[3])
    order = synthetic_store.frame_ids.index
    assert all(k == sorted(k, key=order) for k in choices.values())


def test_annotations_come_from_the_ground_truth_alike_in_every_strategy(synthetic_store):
    config = smoke_config()
    names = ClassSet.from_dict(config["classes"]["propagation"]).names
    style = {"style": "exact", "boundary_px": 2, "skip_small": 0.5, "small_object_px": 10_000}
    one = AnnotatedFrames(synthetic_store, ["000003", "000006"], style, names, seed=0)
    other = AnnotatedFrames(synthetic_store, ["000006"], style, names, seed=0)
    assert np.array_equal(one.label("000006"), other.label("000006"))
    gt = synthetic_store.gt("000006")
    labelled = one.label("000006") > 0
    assert labelled.any() and (one.label("000006")[labelled] == gt[labelled]).all() and not labelled.all()
    with pytest.raises(KeyError):
        other.label("000003")


def test_budget_points_on_a_tiny_sequence(synthetic_store, tmp_path):
    """Every point is scored on every 2nd frame that is not one of its keyframes, and labels them;
    the file round-trips; the table and its reading come out of the points."""
    config = smoke_config()
    classes = ClassSet.from_dict(config["classes"]["propagation"])
    segment_sequence(synthetic_store, config["superpixels"], tmp_path / "sp", progress=False)
    superpixels = read_superpixels(tmp_path / "sp", synthetic_store.size)
    points = {}
    for strategy in ("uniform", "suggested"):
        run = budget_points(
            synthetic_store,
            strategy,
            [1, 3],
            synthetic_store.poses_gt(),
            superpixels,
            method_settings(config, OURS),
            classes.palette,
            config["dataset"]["annotation"],
            classes.names,
            every=2,
        )
        write_points(tmp_path / f"{strategy}.json", synthetic_store.name, strategy, run)
        points[(synthetic_store.name, strategy)] = read_points(tmp_path / f"{strategy}.json")
        assert [p["budget"] for p in run] == [1, 3] and all(
            p["frames"] == [f for f in synthetic_store.frame_ids[::2] if f not in p["keyframes"]] for p in run
        )
        assert np.array_equal(points[(synthetic_store.name, strategy)][1]["confusions"], run[1]["confusions"])
        accuracy = [np.trace(p["confusions"].sum(axis=0)) / p["confusions"].sum() for p in run]
        assert min(accuracy) > 0.5, (
            strategy,
            accuracy,
        )  # labels propagate (one keyframe alone already labels most pixels)
    table = budget_table(budget_records(points), classes.names)
    assert list(table["strategy"]) == ["suggested", "suggested", "uniform", "uniform"] and list(table["keyframes"]) == [
        1,
        3,
        1,
        3,
    ]
    assert table["mean_iou"].between(0, 100).all() and table["uniform_keyframes_same_iou"].iloc[2:].isna().all()
    assert "Goal (the same mean IoU with at least 30 % fewer keyframes)" in reading(table)


def test_uniform_need_interpolates_and_never_extrapolates():
    curve = pd.DataFrame({"keyframes": [2, 4, 8], "mean_iou": [50.0, 60.0, 70.0]})
    assert uniform_need(curve, 55.0) == pytest.approx(3.0) and uniform_need(curve, 65.0) == pytest.approx(6.0)
    assert uniform_need(curve, 50.0) == pytest.approx(2.0)
    assert np.isnan(uniform_need(curve, 45.0)) and np.isnan(uniform_need(curve, 75.0))


def test_reading_states_the_goal_per_budget():
    table = pd.DataFrame(
        {
            "strategy": ["suggested", "suggested", "suggested", "uniform", "uniform", "uniform"],
            "keyframes": [2, 4, 8, 2, 4, 8],
            "mean_iou": [60.0, 71.0, 55.0, 50.0, 60.0, 70.0],
            "uniform_keyframes_same_iou": [4.0, np.nan, 3.0, np.nan, np.nan, np.nan],
            "keyframes_saved_percent": [50.0, np.nan, -166.7, np.nan, np.nan, np.nan],
        }
    )
    text = reading(table)
    assert (
        "2 suggested keyframes: mean IoU 60.0 %, which uniform spacing reaches with 4.00: 50 % fewer keyframes." in text
    )
    assert (
        "8 suggested keyframes: mean IoU 55.0 %, which uniform spacing reaches with 3.00: 167 % more keyframes." in text
    )
    assert "outside uniform spacing's curve" in text and "holds in part at 1 of 2 compared budgets" in text

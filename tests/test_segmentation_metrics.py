"""Table 1 metrics on hand-made volumes with known answers."""

import numpy as np
import pytest

from labelprop.segmentation.supervoxel_metrics import (
    boundary_recall,
    evaluate,
    explained_variation,
    undersegmentation_accuracy_2d,
    undersegmentation_accuracy_3d,
)


def vol(*frames):
    """Frames given as lists of rows -> (N, H, W) int array."""
    return np.array(frames, dtype=np.int64)


def test_ue_and_accuracy_known_answer():
    gt = vol([[0, 0, 1, 1]], [[0, 0, 1, 1]])
    seg = vol([[5, 5, 5, 6]], [[5, 5, 5, 6]])
    # g0 meets s5 (6 voxels): (6 - 4) / 4; g1 meets s5 and s6: (6 + 2 - 4) / 4
    assert undersegmentation_accuracy_3d(gt, seg) == pytest.approx((0.75, 0.75))
    # per frame: g0 (3 - 2) / 2, g1 (3 + 1 - 2) / 2; s5 is mostly g0, so g1 keeps only s6
    assert undersegmentation_accuracy_2d(gt, seg) == pytest.approx((0.75, 0.75))


def test_temporal_inconsistency_costs_3d_not_2d():
    gt = vol([[0, 0, 1, 1]], [[0, 0, 1, 1]])
    swapped = vol([[1, 1, 2, 2]], [[2, 2, 1, 1]])  # perfect in each frame, ids swap over time
    assert undersegmentation_accuracy_2d(gt, swapped) == pytest.approx((0.0, 1.0))
    # each supervoxel lies half in each ground-truth segment: UE (8 - 4) / 4, no majority
    assert undersegmentation_accuracy_3d(gt, swapped) == pytest.approx((1.0, 0.0))


def test_perfect_segmentation_scores_best():
    gt = vol([[0, 0, 1], [2, 2, 1]], [[0, 1, 1], [2, 2, 1]])
    color = np.random.default_rng(0).integers(0, 255, size=gt.shape + (3,))
    scores = evaluate(gt, gt + 7, color, tolerance=0)
    assert scores["ue_2d"] == scores["ue_3d"] == 0.0
    assert scores["accuracy_2d"] == scores["accuracy_3d"] == 1.0
    assert scores["boundary_2d"] == scores["boundary_3d"] == 1.0


def test_min_gt_size_drops_slivers_from_the_mean():
    gt = vol([[0, 0, 0, 1]])
    seg = vol([[4, 4, 4, 4]])
    assert undersegmentation_accuracy_3d(gt, seg) == pytest.approx(((1 / 3 + 3) / 2, (1 + 0) / 2))
    assert undersegmentation_accuracy_3d(gt, seg, min_gt_size=2) == pytest.approx((1 / 3, 1.0))


def test_boundary_recall_tolerance():
    gt = vol([[0, 0, 1, 1]])  # boundary marked at column 1
    shifted = vol([[0, 0, 0, 1]])  # boundary at column 2
    assert boundary_recall(gt, shifted, temporal=False, tolerance=0) == 0.0
    assert boundary_recall(gt, shifted, temporal=False, tolerance=1) == 1.0
    assert boundary_recall(gt, vol([[3, 3, 3, 3]]), temporal=False, tolerance=1) == 0.0


def test_boundary_recall_between_frames():
    gt = vol([[0, 0]], [[1, 1]])  # no boundary inside a frame, one between the frames
    constant = vol([[5, 5]], [[5, 5]])
    changing = vol([[5, 5]], [[6, 6]])
    assert boundary_recall(gt, constant, temporal=True, tolerance=1) == 0.0
    assert boundary_recall(gt, changing, temporal=True, tolerance=1) == 1.0
    assert boundary_recall(gt, constant, temporal=False, tolerance=1) == 1.0  # no within-frame ground-truth boundary


def test_explained_variation_known_answer():
    values = np.array([0.0, 0.0, 2.0, 2.0]).reshape(1, 1, 4, 1)
    assert explained_variation(vol([[1, 1, 2, 2]]), values) == pytest.approx(1.0)
    assert explained_variation(vol([[1, 1, 1, 1]]), values) == pytest.approx(0.0)
    # mean 1; segment means 0 and 4/3: (1 + 3 * (1/3)^2) / 4
    assert explained_variation(vol([[1, 2, 2, 2]]), values) == pytest.approx(1 / 3)


def test_evaluate_rejects_mismatched_shapes():
    with pytest.raises(ValueError, match="shapes differ"):
        evaluate(vol([[0, 1]]), vol([[0, 1, 2]]), np.zeros((1, 1, 2, 3)), tolerance=1)

"""Temporal-consistency metrics and Table 1's new rows and columns, on hand-made cases."""

import numpy as np
import pytest

from labelprop.config.segmentation import MatchingConfig
from labelprop.evaluation.mapping_table1 import COLUMNS, table1
from labelprop.geometry import Intrinsics
from labelprop.segmentation.supervoxel_metrics import ue_accuracy_2d, ue_accuracy_3d
from labelprop.segmentation.temporal import correspondences, mean_segment_frames, switch_fraction, temporal_scores

INTR = Intrinsics(4, 4, 4.0, 4.0, 1.5, 1.5)
MATCHING = MatchingConfig(min_depth_m=0.1, max_depth_m=10.0, occlusion_tolerance=0.05)


def two_frames():
    """4x4 frames of two segments (left, right); frame 1 relabels the right half."""
    first = np.array([[1, 1, 2, 2]] * 4, dtype=np.uint32)
    second = np.where(first == 2, 3, first).astype(np.uint32)
    return np.stack([first, second])


def test_switch_fraction_two_frames_identity_pose():
    labels = two_frames()
    poses = [np.eye(4)] * 2
    pairs = correspondences([np.full((4, 4), 2.0)] * 2, poses, INTR, MATCHING)
    assert len(pairs) == 1 and np.array_equal(pairs[0][0], pairs[0][1])  # every pixel corresponds to itself
    assert switch_fraction(labels, pairs) == pytest.approx(0.5)  # the 8 right-half pixels changed id
    assert switch_fraction(np.stack([labels[0]] * 2), pairs) == 0.0
    no_depth = correspondences([np.zeros((4, 4))] * 2, poses, INTR, MATCHING)  # no 3D point: nothing to compare
    assert np.isnan(switch_fraction(labels, no_depth))


def test_switch_fraction_follows_the_camera():
    """The camera moves so the scene shifts by one column: ids that move with it do not switch."""
    depth = np.full((4, 4), 2.0)
    shift = np.eye(4)
    shift[0, 3] = 2.0 / 4.0  # x = one pixel at 2 m depth with fx = 4
    first = np.array([[1, 2, 3, 4]] * 4, dtype=np.uint32)
    moved = np.array([[2, 3, 4, 5]] * 4, dtype=np.uint32)  # what was in column c is now in c-1
    pairs = correspondences([depth, depth], [np.eye(4), shift], INTR, MATCHING)
    assert len(pairs[0][0]) == 12  # the last column of frame 1 sees ground frame 0 did not
    scores = temporal_scores(np.stack([first, moved]), pairs)
    assert scores["switch_fraction"] == 0.0 and scores["mean_segment_frames"] == pytest.approx(8 / 5)
    assert switch_fraction(np.stack([first, first]), pairs) == 1.0


def test_mean_segment_frames_counts_frames_of_each_id():
    labels = two_frames()
    assert mean_segment_frames(labels) == pytest.approx((2 + 1 + 1) / 3)  # id 1 in both frames, 2 and 3 in one
    gap = np.stack([labels[0], labels[1], labels[0]])  # id 2 leaves and comes back: 2 frames, not 3
    assert mean_segment_frames(gap) == pytest.approx((3 + 2 + 1) / 3)


def test_median_beside_mean():
    gt = np.array([[[0, 0, 1, 1, 2, 2, 2, 2]]])
    seg = np.array([[[5, 5, 5, 6, 6, 7, 7, 7]]])
    # UE: g0 (3 - 2) / 2, g1 (3 + 2 - 2) / 2, g2 (2 + 3 - 4) / 4 -> mean 3/4, median 1/2
    ue, median, _ = ue_accuracy_3d(gt, seg)
    assert (ue, median) == pytest.approx((0.75, 0.5))
    assert ue_accuracy_2d(gt, seg)[:2] == pytest.approx((0.75, 0.5))


def test_table_rows_and_columns_from_dicts():
    def scores(value):
        return {c: value for c in COLUMNS}

    rows = [
        {"scene": s, "paper_scene": "scene1", "method": m, **scores(v + k)}
        for k, s in enumerate(["b", "a"])
        for m, v in (
            ("independent", 1.0),
            ("consistent", 2.0),
            ("streamgbh_total", 3.0),
            ("consistent_nocarry", 4.0),
            ("streamgbh", 5.0),
        )
    ]
    table = table1(rows)
    order = ["streamgbh", "streamgbh_total", "consistent", "consistent_nocarry", "independent"]
    assert list(table["method"]) == order * 3 and list(table["scene"]) == ["b"] * 5 + ["a"] * 5 + ["mean"] * 5
    for column in ("ue_3d_median", "ue_2d_median", "mean_segment_frames", "switch_fraction", "segments_total"):
        assert column in table.columns
    means = table[table["scene"] == "mean"].set_index("method")
    assert means.loc["independent", "switch_fraction"] == pytest.approx(1.5)
    # paper columns only on the rows the paper has
    paper = table.set_index(["scene", "method"])["paper_accuracy_3d"]
    assert paper["b", "consistent"] == pytest.approx(0.7793) and paper["b", "streamgbh"] == pytest.approx(0.3942)
    assert paper[["b"]].drop(["consistent", "streamgbh"], level="method").isna().all()


def test_level_curve_points_and_figure(tmp_path):
    from labelprop.evaluation.level_curve import CURVE_METRICS, curve_points
    from labelprop.figures.common import read_figure
    from labelprop.figures.level_curve import level_curve_figure

    def scores(total):
        return {**{c: 0.5 for c in COLUMNS}, "segments_total": total}

    levels = [[{"level": k, **scores(1000 // (k + 1))} for k in range(3)] for _ in range(2)]
    metrics = [
        {
            m: scores(t)
            for m, t in (("streamgbh", 500), ("consistent", 100), ("consistent_nocarry", 120), ("independent", 4000))
        }
    ] * 2
    points = curve_points(["s1", "s2"], levels, metrics)
    assert len(points) == 2 * (3 + 3)
    assert list(points[points["scene"] == "s1"]["method"]) == ["streamgbh"] * 3 + [
        "consistent",
        "consistent_nocarry",
        "independent",
    ]
    assert points["level"].isna().sum() == 6 and list(points["level"].dropna()[:3]) == [0, 1, 2]
    level_curve_figure(points, tmp_path / "curve.png")
    _, panels = read_figure(tmp_path / "curve.png")
    assert [p.ylabel for p in panels] == CURVE_METRICS

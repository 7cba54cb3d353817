"""Voxel evidence, the unaries and fusions of the Table 3 ablation, its grid, table and claim tests."""

from __future__ import annotations

import numpy as np
import pytest

from labelprop.config.mapping import MappingCrfConfig, MappingTransferConfig
from labelprop.errors import InputError
from labelprop.evaluation.mapping_ablation import (
    CEILING,
    CLAIMS,
    FLOOR,
    ablation_table,
    claim_tests,
    floor_accuracies,
    reading,
)
from labelprop.mapping.ablation import oracle_scores, segment_scores
from labelprop.mapping.cells import FUSIONS, PAPER_BASELINE, PAPER_OURS, cell_name, cells, evidence_variants
from labelprop.mapping.evidence import EvidenceAccumulator, VoxelEvidence, read_evidence, write_evidence
from labelprop.mapping.fusion import FusedPixels
from labelprop.mapping.labelling import label_voxels, unary_energy, voxel_accuracy
from labelprop.semantics.sequence import SegmentTable

CRF = MappingCrfConfig()  # the schema's defaults


def two_voxel_fusion() -> FusedPixels:
    """One 2x2 frame: pixels 0, 1, 2 fused into voxel 0, pixel 3 into voxel 1."""
    voxel = np.array([0, 0, 0, 1])
    return FusedPixels(
        0.05,
        np.zeros(4, np.int32),
        np.arange(4),
        voxel,
        np.zeros((2, 3), np.int64),
        np.array([[0, 0, 0], [1, 0, 0]], np.float32),
        np.full((2, 3), 128, np.float32),
        np.bincount(voxel),
    )


def test_evidence_sums_votes_logs_and_probabilities_by_hand():
    fused = two_voxel_fusion()
    segments = np.array([[1, 1], [2, 2]], np.uint32)  # pixels 0, 1 in segment 1; pixels 2, 3 in segment 2
    probs = np.array([[0.9, 0.1], [0.2, 0.8]])
    acc = EvidenceAccumulator(fused, 2, 1e-4)
    acc.add_frame(0, segments, np.array([1, 2]), probs, "frame 0")
    ev = acc.evidence(np.array([1, 2]))
    np.testing.assert_array_equal(ev.votes, [[2, 1], [0, 1]])
    np.testing.assert_allclose(ev.prob_sum, [[2.0, 1.0], [0.2, 0.8]])
    np.testing.assert_allclose(ev.log_sum[0], [2 * np.log(0.9) + np.log(0.2), 2 * np.log(0.1) + np.log(0.8)])
    np.testing.assert_array_equal(ev.count, [3, 1])


def test_evidence_names_a_segment_without_scores():
    acc = EvidenceAccumulator(two_voxel_fusion(), 2, 1e-4)
    with pytest.raises(InputError, match="frame 7"):
        acc.add_frame(0, np.array([[1, 1], [3, 3]], np.uint32), np.array([1, 2]), np.full((2, 2), 0.5), "frame 7")


def evidence(votes, prob_sum, log_sum, truth) -> VoxelEvidence:
    votes = np.asarray(votes)
    n = len(votes)
    return VoxelEvidence(
        votes,
        np.asarray(log_sum, float),
        np.asarray(prob_sum, float),
        votes.sum(axis=1),
        np.asarray(truth),
        np.arange(3 * n, dtype=np.float32).reshape(n, 3) * 10,
        np.zeros((n, 3), np.float32),
    )


def test_unaries_by_hand_and_where_they_disagree():
    # one voxel of 4 pixels: three say 0.9 / 0.1, one is a confident 0.001 / 0.999
    p = np.array([[0.9, 0.1], [0.9, 0.1], [0.9, 0.1], [0.001, 0.999]])
    ev = evidence([[3, 1]], [p.sum(axis=0)], [np.log(p).sum(axis=0)], [1])
    np.testing.assert_allclose(unary_energy(ev, "geometric", 1e-4), -np.log(p).mean(axis=0)[None])
    np.testing.assert_allclose(unary_energy(ev, "arithmetic", 1e-4), -np.log(p.mean(axis=0))[None])
    np.testing.assert_allclose(unary_energy(ev, "votes", 1e-4), -np.log([[3 / 4, 1 / 4]]))
    # the geometric mean follows the one confident pixel, the arithmetic mean and the votes do not
    assert unary_energy(ev, "geometric", 1e-4).argmin() == 1
    assert unary_energy(ev, "arithmetic", 1e-4).argmin() == 0 and unary_energy(ev, "votes", 1e-4).argmin() == 0
    with pytest.raises(ValueError, match="unknown unary"):
        unary_energy(ev, "median", 1e-4)


def test_vote_fusion_is_the_majority_and_crf_cells_label_every_voxel():
    ev = evidence(
        [[3, 1], [0, 2], [1, 4]], [[3, 1], [0, 2], [1, 4]], np.log([[0.7, 0.3], [0.1, 0.9], [0.2, 0.8]]), [1, 2, 0]
    )
    labels, seconds = label_voxels(ev, "vote", None)
    np.testing.assert_array_equal(labels, [1, 2, 2])
    assert seconds == 0.0
    assert voxel_accuracy(ev.truth, labels) == 1.0  # the unknown voxel is left out
    for fusion in FUSIONS[1:]:
        crf_labels, _ = label_voxels(ev, fusion, CRF)
        assert crf_labels.shape == (3,) and set(crf_labels.tolist()) <= {1, 2}


def test_evidence_round_trip_and_a_truncated_file(tmp_path):
    ev = evidence([[3, 1]], [[2.0, 2.0]], [[-1.0, -2.0]], [1])
    write_evidence(tmp_path / "e.npz", ev)
    back = read_evidence(tmp_path / "e.npz")
    for name in ("votes", "log_sum", "prob_sum", "count", "truth", "centroid", "color"):
        np.testing.assert_array_equal(getattr(back, name), getattr(ev, name))
    (tmp_path / "bad.npz").write_bytes(b"not a zip")
    with pytest.raises(InputError, match="bad.npz"):
        read_evidence(tmp_path / "bad.npz")


def test_grid_crosses_every_switch_once():
    grid = cells()
    assert len(grid) == len(set(grid)) == 23
    assert PAPER_BASELINE in grid and PAPER_OURS in grid
    assert ("independent", "transferred") not in evidence_variants()  # fresh ids carry nothing over
    assert {c[2] for c in grid if c[1] == "oracle"} == {"vote"}
    assert {c[2] for c in grid if c[:2] == ("consistent_nocarry", "transferred")} == set(FUSIONS)
    for _, better, worse in CLAIMS:
        assert better in grid and worse in grid
        assert sum(a != b for a, b in zip(better, worse)) == 1 or (better, worse) == (PAPER_OURS, PAPER_BASELINE)


def test_oracle_scores_are_one_hot_on_the_true_class():
    table = SegmentTable(
        np.array([0, 0, 1]), np.array([1, 2, 1]), np.zeros((3, 4), np.float32), np.array([2, 0, 1]), np.full(3, -1)
    )
    frames = oracle_scores(table, 3)
    np.testing.assert_array_equal(frames[0][0], [1, 2])
    np.testing.assert_array_equal(frames[0][1], [[0, 1, 0], [1 / 3, 1 / 3, 1 / 3]])
    np.testing.assert_array_equal(frames[1][1], [[1, 0, 0]])
    with pytest.raises(ValueError, match="carry over"):
        segment_scores("transferred", table, SvmStandIn(), None, MappingTransferConfig(), 3)


class SvmStandIn:
    n_labels = 3

    def predict_proba(self, features):
        return np.full((len(features), 3), 1 / 3, np.float32)


def test_floor_is_the_other_scenes_most_frequent_class():
    counts = {"a": np.array([5, 10, 0, 90]), "b": np.array([0, 30, 70, 0]), "c": np.array([0, 0, 50, 50])}
    floor = floor_accuracies(counts)
    # a: the others' most frequent known class is 2 (70 + 50): none of a's 100 known voxels;
    # b: class 3 (90 + 50), none of b's; c: class 3 (90 + 0), 50 of c's 100
    assert floor == pytest.approx({"a": 0.0, "b": 0.0, "c": 50.0})


def test_table_and_claims_from_cell_scores():
    scenes = ["s1", "s2", "s3"]
    grid = cells()
    accuracy = {(cell_name(*c), s): 0.5 for c in grid for s in scenes}
    for s, gain in zip(scenes, (0.10, 0.12, 0.08)):
        accuracy[(cell_name(*PAPER_OURS), s)] = 0.5 + gain
    for s in scenes:
        for c in grid:
            if c[1] == "oracle":
                accuracy[(cell_name(*c), s)] = 0.95
    counts = {s: np.array([0, 60, 40]) for s in scenes}
    table = ablation_table(grid, scenes, accuracy, counts)
    assert table.iloc[0].role == FLOOR and table.iloc[0]["mean"] == pytest.approx(60.0)
    assert (table.role == CEILING).sum() == 3
    ours = table[(table.segments == "consistent") & (table.scores == "transferred") & (table.fusion == "crf_geometric")]
    assert ours.iloc[0]["mean"] == pytest.approx(60.0) and ours.iloc[0].role == "paper 2's method (ours)"
    tests = claim_tests(table, scenes).set_index("claim")
    assert tests.loc["ours beats the baseline (Table 3)", "mean_gain"] == pytest.approx(10.0)
    assert tests.loc["ours beats the baseline (Table 3)", "verdict"] == "holds"
    assert tests.loc["consistent segments beat independent ones (SVM scores, vote)", "verdict"] == "undecided"
    # +10 points on 3 scenes: p = 0.016 alone, but Holm's correction over the 9 claims leaves it undecided
    assert tests.loc["ours beats the baseline (Table 3)", "family_tests"] == 9
    assert tests.loc["ours beats the baseline (Table 3)", "p_holm"] == pytest.approx(
        9 * tests.loc["ours beats the baseline (Table 3)", "p_value"]
    )
    text = reading(table, claim_tests(table, scenes), scenes)
    assert "uncorrected: holds" in text and "95.0 % (independent)" in text
    assert "Family of claims: 9 tests" in text and "largest of 20 cells' means" in text


def test_each_row_has_a_mean_and_its_interval_over_the_scenes():
    scenes = ["s1", "s2", "s3"]
    grid = cells()
    accuracy = {(cell_name(*c), s): v for c in grid for s, v in zip(scenes, (0.5, 0.6, 0.7))}
    table = ablation_table(grid, scenes, accuracy, {s: np.array([0, 60, 40]) for s in scenes})
    row = table.iloc[1]
    assert row["mean"] == pytest.approx(60.0)
    half = 4.302652729911275 * 10.0 / np.sqrt(3)  # t(0.975, 2) * sd / sqrt(n)
    assert (row.ci_low, row.ci_high) == pytest.approx((60.0 - half, 60.0 + half))
    assert table.iloc[0].ci_low == table.iloc[0].ci_high == pytest.approx(60.0)  # the floor: the same on every scene


def test_the_reading_names_what_holds_the_maps_back_from_the_ceilings():
    from labelprop.evaluation.mapping_ablation import limiting_part

    # scores lose 97.5 - 77.5 = 20 points, segments 2.5: the scores hold the maps back
    assert limiting_part(77.5, 97.5) == ": the segments are not what holds the maps back; the classifier's scores are."
    # scores lose 2, segments 20: the segments do
    assert limiting_part(78.0, 80.0) == ": the classifier's scores are not what holds the maps back; the segments are."
    assert limiting_part(78.0, float("nan")) == "."

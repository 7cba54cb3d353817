"""Table II's new rows on hand-made cases: floors, the superpixel oracle, pixel votes, the paper's
decode, the refined decode that cuts a superpixel, and the bootstrap intervals."""

import json
import shutil
from dataclasses import replace

import numpy as np
import pandas as pd
import pytest

from labelprop.bootstrap import (
    block_weights,
    bootstrap_p,
    frame_intervals,
    percentile_interval,
    resampling_weights,
    usable_block,
)
from labelprop.config.propagation import CrfConfig, RefinedConfig
from labelprop.crf.potts import potts_energy
from labelprop.evaluation.paired import mean_interval, paired_t
from labelprop.evaluation.power import detectable_gain_normal
from labelprop.evaluation.table2 import dense_protocol_note, evaluate_frames, paired_differences, propagation_table
from labelprop.io import FrameStore
from labelprop.io.propagated import PropagatedLabels
from labelprop.metrics import batch_scores, confusion_matrix, scores
from labelprop.propagation.decode import decode_labels, decode_paper, decode_refined, labelling_energy
from labelprop.propagation.floors import floor_source, propagate_floor
from labelprop.propagation.oracle import oracle_frames, propagate_oracle, superpixel_oracle
from labelprop.propagation.pixel_votes import pixel_vote_fractions, winning_votes

FRAMES = [f"{i:02d}" for i in range(10)]
CRF = CrfConfig(potts=1.0, band_px=2, no_evidence="crf", max_cycles=2)
REFINED = RefinedConfig(vote_weight=1.0, contrast=True, max_cycles=2)


def test_floors_copy_the_previous_or_the_nearest_keyframe():
    propagate = ["02", "08"]
    assert floor_source(FRAMES, propagate, "00", "copy_previous_keyframe") == "02"  # before the first: the first
    assert floor_source(FRAMES, propagate, "07", "copy_previous_keyframe") == "02"
    assert floor_source(FRAMES, propagate, "09", "copy_previous_keyframe") == "08"
    assert floor_source(FRAMES, propagate, "06", "copy_nearest_keyframe") == "08"
    assert floor_source(FRAMES, propagate, "05", "copy_nearest_keyframe") == "02"  # a tie goes to the earlier one
    assert floor_source(FRAMES, propagate, "04", "copy_nearest_keyframe") == "02"
    with pytest.raises(ValueError, match="floor method"):
        floor_source(FRAMES, propagate, "04", "copy_random")


def test_floor_run_writes_the_keyframe_annotation(synthetic_store, tmp_path):
    keyframes = synthetic_store.keyframes
    targets = [f for f in synthetic_store.frame_ids if f not in keyframes[:2]]
    propagate_floor(
        synthetic_store,
        keyframes[:2],
        "copy_previous_keyframe",
        [(0, 0, 0)] * 12,
        tmp_path / "floor",
        targets,
        progress=False,
    )
    out = PropagatedLabels(tmp_path / "floor", synthetic_store.size)
    assert out.frames == targets
    assert np.array_equal(out.labels(targets[-1]), synthetic_store.label(keyframes[1]))


def test_superpixel_oracle_on_a_two_superpixel_frame():
    segments = np.zeros((4, 6), np.int32)
    segments[:, 3:] = 1
    truth = np.ones((4, 6), np.uint8)
    truth[:, 2:] = 2  # superpixel 0 is 2/3 class 1, superpixel 1 all class 2
    truth[0, 3] = 0  # unlabelled pixels never vote
    oracle = superpixel_oracle(segments, truth, 3)
    assert np.array_equal(oracle[:, :3], np.ones((4, 3))) and np.array_equal(oracle[:, 3:], np.full((4, 3), 2))
    # its accuracy is the best any superpixel-constant labelling gets: 4 of 24 pixels wrong
    assert scores(confusion_matrix(truth, oracle, 3))["global"] == pytest.approx(19 / 23)
    assert superpixel_oracle(segments, np.zeros((4, 6), np.uint8), 3).max() == 0


def test_pixel_votes_fractions_and_ties_to_the_nearest_keyframe():
    near = (np.array([0, 1, 2]), np.array([1, 1, 2]), False)
    far = (
        np.array([1, 2, 2, 2, 3]),
        np.array([2, 1, 2, 2, 2]),
        True,
    )  # pixel 2: two classes, one twice, from one keyframe
    fractions = pixel_vote_fractions([near, far], 5, 3)
    np.testing.assert_allclose(fractions[:4], [[0, 1, 0], [0, 0.5, 0.5], [0, 0.5, 1.0], [0, 0, 1]])
    assert fractions[4].sum() == 0
    labels = winning_votes(fractions, pixel_vote_fractions([near], 5, 3))
    assert labels.tolist() == [1, 1, 2, 2, 0]  # pixel 1 ties 1:1 and takes the nearer keyframe's class


def cut_superpixel_case():
    """One superpixel over a dark-left / bright-right frame; the keyframes' votes say the left is
    class 1 and the right class 2, with holes (no depth) near the boundary."""
    height, width = 8, 12
    color = np.full((height, width, 3), 40, np.uint8)
    color[:, 7:] = 220
    truth = np.ones((height, width), np.uint8)
    truth[:, 7:] = 2
    segments = np.zeros((height, width), np.int32)
    votes = np.zeros((height * width, 3), np.float32)
    flat = truth.ravel()
    votes[np.arange(flat.size), flat] = 1.0
    holes = np.zeros((height, width), bool)
    holes[:, 5:9] = True  # four columns around the boundary get no vote
    votes[holes.ravel()] = 0.0
    scores_sp = np.array([[0.0, 0.55, 0.45]], np.float32)  # the pooled fractions favour class 1
    return color, truth, segments, votes, scores_sp


def test_refined_decode_recovers_a_boundary_that_cuts_a_superpixel():
    color, truth, segments, votes, scores_sp = cut_superpixel_case()
    ours, _ = decode_labels(scores_sp, segments, CRF)
    assert (ours == 1).all()  # superpixel-constant: the whole right side is wrong
    refined, confidence = decode_refined(scores_sp, votes, segments, color, CRF, REFINED)
    assert np.array_equal(refined, truth)  # the holes follow the colour edge
    assert confidence.min() > 0
    without_contrast = decode_refined(scores_sp, votes, segments, color, CRF, replace(REFINED, contrast=False))[0]
    assert (without_contrast != truth).sum() > 0  # a plain Potts cut does not know where the edge is


def test_paper_decode_reaches_at_most_the_energy_of_ours():
    rng = np.random.default_rng(0)
    segments = rng.integers(0, 6, (10, 12)).astype(np.int32)
    fractions = rng.random((6, 5)).astype(np.float32)
    fractions[:, 3:] = 0  # two classes without evidence: ours never considers them
    ours, _ = decode_labels(fractions, segments, replace(CRF, potts=0.3, band_px=0))
    paper, _ = decode_paper(fractions, segments, 0.3)
    assert labelling_energy(fractions, segments, paper, 0.3) <= labelling_energy(fractions, segments, ours, 0.3) + 1e-9
    independent, _ = decode_paper(fractions, segments, 0.0)
    assert np.array_equal(independent, np.argmax(fractions[:, 1:], axis=1)[segments] + 1)
    energy = potts_energy(-fractions[:, 1:][segments], paper.astype(np.int64) - 1, 0.3)
    assert labelling_energy(fractions, segments, paper, 0.3) == pytest.approx(energy / segments.size)


def test_batch_scores_match_scores():
    rng = np.random.default_rng(1)
    stack = rng.integers(0, 50, (7, 4, 4))
    stack[2, 3] = 0  # a class absent from one matrix
    batch = batch_scores(stack)
    for i, confusion in enumerate(stack):
        one = scores(confusion)
        for metric in ("global", "average_per_class", "mean_iou"):
            assert batch[metric][i] == pytest.approx(one[metric])


def test_bootstrap_intervals_on_known_cases():
    # frames with identical confusions: no spread at all, whatever the block
    frame = np.array([[0, 0, 0], [0, 8, 2], [0, 0, 10]])
    for block in (1, 2):
        assert frame_intervals(np.stack([frame] * 4), block)["global"] == pytest.approx((90.0, 90.0))
    assert np.isnan(frame_intervals(frame[None])["global"][0])  # one frame: no interval
    assert percentile_interval(np.array([np.nan])) != percentile_interval(np.array([np.nan]))  # NaN, NaN
    # p of the samples against zero: all above -> (0 + 1) / 2001 on the near side, doubled; all zero -> 1
    assert bootstrap_p(np.ones(2000)) == pytest.approx(2 / 2001) and bootstrap_p(np.zeros(10)) == 1.0
    assert bootstrap_p(np.array([-1.0, 1.0, 2.0, 3.0])) == pytest.approx(2 * 2 / 5)
    assert np.isnan(bootstrap_p(np.array([np.nan])))


def test_block_weights_draw_whole_blocks_and_reduce_to_the_plain_bootstrap():
    weights = block_weights(10, 3, draws=500)
    assert weights.shape == (500, 10) and (weights.sum(axis=1) == 10).all()
    assert np.array_equal(block_weights(10, 3, draws=500), weights)  # seeded
    assert np.array_equal(block_weights(10, 1, draws=50), resampling_weights(10, draws=50))
    # circular: every frame, the ends included, is drawn equally often on average
    assert np.allclose(block_weights(10, 3, draws=4000).mean(axis=0), 1.0, atol=0.08)
    # a block never exceeds half the series, so a resample joins at least two blocks
    assert (usable_block(10, 3), usable_block(5, 4), usable_block(1, 5)) == (3, 2, 1)


def test_block_bootstrap_is_wider_than_the_iid_one_on_an_autocorrelated_series():
    """AR(1) with phi = 0.9: the variance of the mean is about (1 + phi) / (1 - phi) = 19 times the
    iid bootstrap's, so blocks of 20 give an interval several times wider than frame-by-frame
    resampling, and closer to the truth measured by simulating the series itself."""
    rng = np.random.default_rng(3)
    phi, n = 0.9, 400

    def series(rng):
        x = np.zeros(n)
        for k in range(1, n):
            x[k] = phi * x[k - 1] + rng.normal()
        return x

    x = series(rng)

    def width(block):
        means = block_weights(n, block) @ x / n
        low, high = percentile_interval(means)
        return high - low

    iid, blocked = width(1), width(20)
    assert blocked > 2.5 * iid
    true_sd = np.std([series(rng).mean() for _ in range(300)])
    assert abs(blocked - 2 * 1.96 * true_sd) < abs(iid - 2 * 1.96 * true_sd)


def _frames(rights, total=20):
    """A (frames, 3, 3) stack: class 1 only, `right` of `total` pixels right in each frame."""
    return np.array([[[0, 0, 0], [0, r, total - r], [0, 0, 0]] for r in rights])


def _records(methods: dict[str, dict[str, list[int]]], protocol: str = "keyframes") -> list[dict]:
    return [
        {"protocol": protocol, "method": m, "variant": "v", "sequence": s, "confusions": _frames(rights)}
        for m, by_sequence in methods.items()
        for s, rights in by_sequence.items()
    ]


def test_paired_differences_and_table_intervals():
    good = np.array([[[0, 0, 0], [0, 9, 1], [0, 0, 10]]] * 3)
    worse = np.array([[[0, 0, 0], [0, 6, 4], [0, 1, 9]]] * 2 + [[[0, 0, 0], [0, 7, 3], [0, 2, 8]]])
    records = [
        {"protocol": "keyframes", "method": m, "variant": "v", "sequence": s, "confusions": c}
        for s in ("a", "b")
        for m, c in (("projection", good), ("optical_flow", worse))
    ]
    differences = paired_differences(records, pairs=(("projection", "optical_flow"), ("projection", "projection")))
    gain = differences[(differences.difference == "projection - optical_flow") & (differences.metric == "global")]
    # +20 points on every frame of 3 and on both sequences: no spread on too few units decides nothing
    assert gain["value"].to_numpy() == pytest.approx([20.0] * 3)
    assert (gain["verdict"] == "undecided").all() and gain["p_value"].isna().all()
    iou = differences[(differences.difference == "projection - optical_flow") & (differences.metric == "mean_iou")]
    assert (iou.loc[iou.sequence != "mean", "verdict"] == "holds").all()  # the IoU gain varies over frames
    same = differences[differences.difference == "projection - projection"]
    assert (same["value"] == 0).all() and (same["verdict"] == "undecided").all()
    table = propagation_table(records, ["unknown", "wall", "floor"])
    row = table[(table.method == "projection") & (table.sequence == "a")].iloc[0]
    assert row["global_ci_low"] == row["global"] == row["global_ci_high"] == 95.0 and row["frames"] == 3
    assert table[table.method == "projection"]["role"].iloc[0] == "ablation: ours without the refinement"


def test_mean_rows_use_the_t_interval_over_sequences_and_the_claims_their_family():
    gains = {"a": [16, 17, 18, 16], "b": [15, 15, 16, 17], "c": [18, 19, 18, 19]}
    records = _records(
        {"projection_paper": gains, "optical_flow": {s: [12, 12, 13, 13] for s in gains}, "projection": gains}
    )
    table = propagation_table(records, ["unknown", "wall"])
    paper = table[(table.method == "projection_paper")].set_index("sequence")
    expected = mean_interval(paper.loc[["a", "b", "c"], "global"].to_numpy())
    assert (paper.loc["mean", "global_ci_low"], paper.loc["mean", "global_ci_high"]) == pytest.approx(expected[1:])
    assert paper.loc["mean", "paper_global"] == 96.1  # paper 1's own method sits beside projection_paper
    pairs = (("projection_paper", "optical_flow"), ("projection", "projection_paper"))
    differences = paired_differences(records, pairs=pairs).set_index(["difference", "sequence", "metric"])
    claim = differences.loc[("projection_paper - optical_flow", "mean", "global")]
    per_sequence = [differences.loc[("projection_paper - optical_flow", s, "global"), "value"] for s in gains]
    test = paired_t(np.array(per_sequence), np.zeros(3))
    assert (claim["ci_low"], claim["ci_high"], claim["p_value"]) == pytest.approx(
        (test["ci_low"], test["ci_high"], test["p_value"])
    )
    assert claim["test"] == "paired t-test (two-sided) over sequences" and claim["paper_gain"] == pytest.approx(2.2)
    # the family: 2 claims x 2 metrics on one protocol; average per class is reported outside it
    assert claim["family_tests"] == 4 and pd.isna(
        differences.loc[(pairs[0][0] + " - optical_flow", "mean", "average_per_class"), "p_holm"]
    )
    assert claim["p_holm"] >= claim["p_value"] and claim["detectable_gain"] > 0
    nothing = differences.loc[("projection - projection_paper", "mean", "global")]
    assert nothing["value"] == 0 and nothing["p_value"] == 1.0 and nothing["reading"] == "undecided"


def test_one_sequence_claims_use_its_block_bootstrap():
    rights = [10, 12, 11, 15, 16, 17, 14, 13, 18, 19]
    records = _records(
        {"projection_paper": {"a": rights}, "optical_flow": {"a": [r - 1 - k % 3 for k, r in enumerate(rights)]}},
        protocol="dense",
    )
    differences = paired_differences(records, pairs=(("projection_paper", "optical_flow"),), block=3)
    rows = differences[differences.metric == "global"].set_index("sequence")
    assert (rows.loc["mean", "ci_low"], rows.loc["mean", "ci_high"]) == (
        rows.loc["a", "ci_low"],
        rows.loc["a", "ci_high"],
    )
    assert rows.loc["mean", "test"].startswith("block bootstrap") and rows.loc["mean", "units"] == 10
    assert rows.loc["mean", "standard_error"] > 0 and rows.loc["mean", "p_value"] < 0.05
    # its detectable gain is the normal form from the bootstrap's standard error at 0.05 / 2
    assert rows.loc["mean", "detectable_gain"] == pytest.approx(
        detectable_gain_normal(rows.loc["mean", "standard_error"], 0.05 / 2)
    )
    table = propagation_table(records, ["unknown", "wall"], block=3)
    mean = table[(table.method == "projection_paper") & (table.sequence == "mean")].iloc[0]
    one = table[(table.method == "projection_paper") & (table.sequence == "a")].iloc[0]
    assert (mean["global_ci_low"], mean["global_ci_high"]) == (one["global_ci_low"], one["global_ci_high"])
    assert np.isfinite(mean["global_ci_low"]) and mean["global_ci_low"] < mean["global"] < mean["global_ci_high"]


def test_reading_page_states_claims_and_the_largest_error_source_from_the_tables():
    from labelprop.evaluation.error_sources import error_causes, error_table
    from labelprop.evaluation.table2_reading import reading_markdown

    good = np.array([[[0, 0, 0], [0, 9, 1], [0, 0, 10]]] * 3)
    worse = np.array([[[0, 0, 0], [0, 6, 4], [0, 1, 9]]] * 2 + [[[0, 0, 0], [0, 7, 3], [0, 2, 8]]])
    records = [
        {"protocol": "dense", "method": m, "variant": "v", "sequence": s, "confusions": c}
        for s in ("a", "b", "c")
        for m, c in (("projection_paper", good), ("optical_flow", worse))
    ]
    table = propagation_table(records, ["unknown", "wall", "floor"])
    truth = np.ones((4, 4), np.uint8)
    predicted = truth.copy()
    predicted[0, :3] = 2  # three pixels wrong where the votes were right and the oracle right: the CRF's doing
    predicted[3, 3] = 2  # one wrong pixel the oracle gets wrong too
    oracle = truth.copy()
    oracle[3, 3] = 2
    causes = error_causes(truth, predicted, truth, oracle, unseen_px=0)
    assert (causes["wrong"], causes["CRF"], causes["superpixel boundary"], causes["unseen"]) == (4, 3, 1, 0)
    errors = error_table([{"method": "projection", "sequence": "a", **causes}])
    page = reading_markdown(table, paired_differences(records), errors)
    claim = next(line for line in page.splitlines() if line.startswith("- paper 1's claim: its method as written"))
    # the same gains on all 3 sequences: no spread on too few units, so the claim is not decided
    assert "**undecided** (IoU, the primary metric, after Holm's correction; uncorrected: undecided" in claim
    assert "paper +2.2" in claim and "paper +13.5" in claim
    assert "Family of claims: 2 tests (1 claim x 2 metrics (global, IoU) x 1 protocol)" in page
    assert "mean over the 3 sequences, 95 % t interval over them" in page
    assert "the largest share is *CRF* (18.75 points), then *superpixel boundary* (6.25)" in page
    assert error_table([]).empty


def test_keyframe_depth_holes_are_filled_from_the_surface_around_them():
    from labelprop.propagation.depth_fill import fill_depth_holes

    rows, cols = np.mgrid[0:48, 0:64]
    plane = (2.0 + 0.01 * cols + 0.005 * rows).astype(np.float32)  # a tilted wall
    depth = plane.copy()
    depth[16:32, 20:40] = 0  # a window: no depth
    filled = fill_depth_holes(depth)
    assert np.array_equal(filled[depth > 0], depth[depth > 0])
    assert (filled > 0).all() and np.abs(filled - plane)[16:32, 20:40].max() < 0.1
    assert np.array_equal(fill_depth_holes(np.zeros((8, 8), np.float32)), np.zeros((8, 8), np.float32))


def keyframes_only(store: FrameStore, folder) -> FrameStore:
    """A copy of `store` without its dense ground truth and instance ids, as real data is."""
    shutil.copytree(store.root, folder)
    shutil.rmtree(folder / "gt")
    shutil.rmtree(folder / "instances")
    meta = json.loads((folder / "sequence.json").read_text())
    (folder / "sequence.json").write_text(json.dumps({**meta, "has_gt": False, "has_instances": False}))
    return FrameStore(folder)


def test_without_dense_ground_truth_the_oracle_and_the_error_breakdown_use_the_evaluation_annotations(
    synthetic_store, tmp_path
):
    from labelprop.evaluation.error_sources import breakdown_protocol, sequence_error_rows

    store = keyframes_only(synthetic_store, tmp_path / "real")
    propagate, evaluate = store.keyframes[::2], store.keyframes[1::2]
    split = {"propagate": propagate, "evaluate": evaluate}
    targets = [f for f in store.frame_ids if f not in propagate]
    superpixels = {f: np.arange(store.size[0] * store.size[1]).reshape(store.size[::-1]) // 40 for f in targets}
    assert oracle_frames(synthetic_store, targets) == targets and oracle_frames(store, targets) == evaluate
    propagate_oracle(store, superpixels, 12, [(0, 0, 0)] * 12, tmp_path / "oracle", targets, progress=False)
    oracle = PropagatedLabels(tmp_path / "oracle", store.size)
    assert oracle.frames == evaluate and oracle.manifest["reference"].startswith("annotations")
    propagate_oracle(synthetic_store, superpixels, 12, [(0, 0, 0)] * 12, tmp_path / "dense", targets, progress=False)
    dense = PropagatedLabels(tmp_path / "dense", store.size)
    assert dense.frames == targets and "reference" not in dense.manifest
    assert "dense" not in evaluate_frames(store, oracle, split, 12)
    assert "dense" in evaluate_frames(synthetic_store, dense, split, 12)
    stores = {"real": store, "synthetic": synthetic_store}
    assert breakdown_protocol(stores) == "keyframes" and breakdown_protocol({"synthetic": synthetic_store}) == "dense"
    assert dense_protocol_note({"synthetic": synthetic_store}) == ""
    assert dense_protocol_note(stores).startswith("No dense protocol: real has no dense ground truth")
    assert "no sequence has dense ground truth" in dense_protocol_note({"real": store})
    runs = {(m, "real"): oracle for m in ("projection", "projection_votes", "superpixel_oracle")}
    rows = sequence_error_rows({"real": store}, {"real": split}, runs, ["projection"], 1, "keyframes")
    # the oracle scored as a method: every pixel it gets wrong is a superpixel boundary error
    assert len(rows) == len(evaluate) and all(r["wrong"] == r["superpixel boundary"] > 0 for r in rows)
    assert sequence_error_rows({"real": store}, {"real": split}, runs, ["projection"], 1, "dense") == []

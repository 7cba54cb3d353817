"""No label without evidence: the mask's rule, its place in the propagated-label format, and the
table that measures what leaving the unreached pixels unlabelled costs and saves."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from PIL import Image

from labelprop.config.propagation import EvidenceConfig
from labelprop.errors import InputError
from labelprop.evaluation.coverage import coverage_counts, coverage_table, error_ratio
from labelprop.evaluation.error_sources import UNSEEN_PX, error_causes
from labelprop.io.propagated import PropagatedLabels, PropagationWriter, masked_labels
from labelprop.propagation.evidence_mask import evidence_mask, reached_pixels, within_reach

PALETTE = [(0, 0, 0), (255, 0, 0), (0, 255, 0)]


def test_a_pixel_has_evidence_within_reach_of_a_label_or_in_a_well_covered_superpixel():
    reached = np.zeros((10, 20), bool)
    reached[0, 0] = True  # one label in the corner of the left superpixel (columns 0..9): 1 % of it
    reached[5:10, 10:20] = True  # half of the right superpixel
    segments = np.zeros((10, 20), np.int32)
    segments[:, 10:] = 1
    config = EvidenceConfig(reach_px=2, min_superpixel_share=0.5)
    mask = evidence_mask(reached, segments, config)
    expected_left = np.zeros((10, 10), bool)
    expected_left[:3, :3] = True  # the corner's reach: its superpixel is barely covered
    expected_left[3:, 8:] = True  # the right block's reach
    assert np.array_equal(mask[:, :10], expected_left)
    assert mask[:, 10:].all()  # covered to the share: every pixel of it
    assert not evidence_mask(reached, segments, EvidenceConfig(reach_px=0, min_superpixel_share=0.6))[0, 10]
    assert evidence_mask(reached, None, config).sum() == 9 + 7 * 12  # no superpixels: reach only
    nothing = evidence_mask(np.zeros((4, 4), bool), np.zeros((4, 4), np.int32), EvidenceConfig(min_superpixel_share=0))
    assert not nothing.any()  # a share of 0 still needs one label in the superpixel


def test_the_reached_pixels_are_every_keyframe_vote_and_the_error_breakdown_shares_the_reach():
    votes = [(np.array([0, 5]), np.array([1, 2]), False), (np.array([5, 11]), np.array([2, 2]), True)]
    reached = reached_pixels(votes, (3, 4))
    assert np.flatnonzero(reached).tolist() == [0, 5, 11]
    assert UNSEEN_PX == EvidenceConfig().reach_px
    truth = np.ones((1, 40), np.uint8)
    label_votes = np.zeros((1, 40), np.uint8)
    label_votes[0, 0] = 1
    causes = error_causes(truth, np.full((1, 40), 2, np.uint8), label_votes, truth)
    assert causes["unseen"] == 40 - (UNSEEN_PX + 1) == int((~within_reach(label_votes > 0, UNSEEN_PX)).sum())


def write_two_frames(out, evidence_of_b=True):
    labels = np.array([[1, 1, 2], [2, 2, 1]], np.uint8)
    mask = np.array([[True, False, True], [False, False, True]])
    with PropagationWriter(out, {"method": "m"}, PALETTE) as writer:
        writer.add("a", labels, np.full(labels.shape, 0.5, np.float32), {}, evidence=mask)
        writer.add("b", labels, np.ones(labels.shape, np.float32), {}, evidence=mask if evidence_of_b else None)
    return labels, mask


def test_the_format_keeps_the_filled_labels_and_the_mask(tmp_path):
    labels, mask = write_two_frames(tmp_path / "run", evidence_of_b=False)
    run = PropagatedLabels(tmp_path / "run")
    assert np.array_equal(run.labels("a"), labels)  # labels/ stays filled: Table II scores every pixel
    assert np.array_equal(run.evidence("a"), mask)
    assert run.unlabelled("a") == 0.5 and json.loads((tmp_path / "run" / "manifest.json").read_text())["frames"]["a"][
        "unlabelled"
    ] == pytest.approx(0.5)
    assert np.array_equal(run.user_labels("a"), np.where(mask, labels, 0))
    assert np.array_equal(run.user_labels("a", "fill"), labels)
    assert run.evidence("b") is None and run.unlabelled("b") is None  # a method without a mask
    assert np.array_equal(run.user_labels("b"), labels)
    assert np.unique(np.array(Image.open(tmp_path / "run" / "evidence" / "a.png"))).tolist() == [0, 255]
    with pytest.raises(ValueError, match="user_labels.unseen must be one of"):
        masked_labels(labels, mask, "guess")


def test_a_broken_mask_is_one_error_naming_its_file(tmp_path):
    write_two_frames(tmp_path / "run")
    path = tmp_path / "run" / "evidence" / "b.png"
    Image.fromarray(np.full((2, 3), 7, np.uint8), mode="L").save(path)
    with pytest.raises(InputError, match="b.png.*0 and 255 only"):
        PropagatedLabels(tmp_path / "run").evidence("b")
    path.unlink()
    with pytest.raises(InputError, match="b.png.*missing"):
        PropagatedLabels(tmp_path / "run").user_labels("b")


def test_the_coverage_table_on_a_hand_made_case():
    truth = np.array([[1, 1, 1, 1, 2, 2, 2, 2, 0, 0]], np.uint8)
    labels = np.array([[1, 1, 1, 2, 1, 1, 2, 2, 1, 1]], np.uint8)
    evidence = np.array([[1, 1, 1, 1, 0, 0, 0, 1, 1, 0]], bool)
    counts = coverage_counts(truth, labels, evidence)
    # labelled 8; kept 5 (3 right of the first 4, the last 2 right); filled 3 (1 right)
    assert counts == {"labelled": 8, "kept": 5, "kept_right": 4, "filled_right": 1}
    rows = [
        {"method": "m", "sequence": "s1", **counts},
        {"method": "m", "sequence": "s2", "labelled": 10, "kept": 10, "kept_right": 10, "filled_right": 0},
    ]
    table = coverage_table(rows)
    assert table["sequence"].tolist() == ["s1", "s2", "mean"]
    s1 = table.iloc[0]
    assert s1["coverage (%)"] == pytest.approx(62.5)
    assert s1["kept accuracy (%)"] == pytest.approx(80.0)
    assert s1["filled accuracy (%)"] == pytest.approx(100.0 / 3)
    assert s1["error ratio"] == pytest.approx((2 / 3) / 0.2)
    s2 = table.iloc[1]
    assert math.isnan(s2["filled accuracy (%)"]) and math.isnan(s2["error ratio"])  # nothing filled
    mean = table.iloc[2]
    assert mean["coverage (%)"] == pytest.approx((62.5 + 100.0) / 2)
    assert mean["kept accuracy (%)"] == pytest.approx(80.0)  # s1 alone: s2 fills nothing
    assert mean["filled accuracy (%)"] == pytest.approx(100.0 / 3)
    assert mean["error ratio"] == pytest.approx((2 / 3) / 0.2)
    assert error_ratio(1.0, 0.5) == math.inf
    assert coverage_table([]).columns.tolist()[:2] == ["method", "sequence"]


@pytest.fixture()
def half_seen(synthetic_store, tmp_path):
    """A run right everywhere whose evidence reaches only the top half of each frame."""
    from conftest import smoke_config
    from labelprop.classes import ClassSet

    store = synthetic_store
    classes = ClassSet.from_dict(smoke_config()["classes"]["propagation"])
    top = np.repeat(np.arange(store.size[1])[:, None] < store.size[1] // 2, store.size[0], axis=1)
    targets = [f for f in store.frame_ids if f not in store.keyframes]
    with PropagationWriter(tmp_path / "run", {"method": "m"}, classes.palette) as writer:
        for frame_id in targets:
            writer.add(frame_id, store.gt(frame_id), np.ones(top.shape, np.float32), {}, evidence=top)
    return store, classes, PropagatedLabels(tmp_path / "run", store.size), top, targets


def test_the_review_page_shows_the_masked_labels_their_unlabelled_share_and_truth_only_where_it_exists(
    half_seen, tmp_path
):
    import dataclasses

    from labelprop.viewer.overlays import frame_layers
    from labelprop.viewer.page import build_page
    from labelprop.viewer.template import TRUTH_BUTTON
    from test_viewer import embedded

    store, classes, run, top, targets = half_seen
    layers = frame_layers(store, run, targets[0])
    assert not layers.labels[~top].any() and np.array_equal(layers.labels[top], store.gt(targets[0])[top])
    assert not layers.confidence[~top].any() and layers.unlabelled == 0.5
    assert np.array_equal(frame_layers(store, run, targets[0], "fill").labels, store.gt(targets[0]))
    page = build_page(store, run, classes, tmp_path / "viewer", progress=False)
    data = embedded(page)
    assert {f["unlabelled"] for f in data["frames"] if f["id"] in targets} == {0.5}
    assert data["has_truth"] and TRUTH_BUTTON in page.read_text()
    store.meta = dataclasses.replace(store.meta, has_gt=False)  # annotated keyframes only, none held out
    try:
        bare = build_page(store, None, classes, tmp_path / "bare", progress=False)
    finally:
        store.meta = dataclasses.replace(store.meta, has_gt=True)
    assert not embedded(bare)["has_truth"] and TRUTH_BUTTON not in bare.read_text()


def test_exports_give_the_masked_labels_unless_told_to_fill(half_seen, tmp_path):
    from labelprop.cli.export import export_png
    from labelprop.io.images import read_label
    from labelprop.labelme.exchange import exported_labels

    store, classes, run, top, targets = half_seen
    frame_id = targets[0]
    export_png(store, run, classes, tmp_path / "png")
    labels = read_label(tmp_path / "png" / "labels" / f"{frame_id}.png")
    assert not labels[~top].any() and np.array_equal(labels[top], store.gt(frame_id)[top])
    confidence = read_label(tmp_path / "png" / "confidence" / f"{frame_id}.png")
    assert not confidence[~top].any() and (confidence[top] == 255).all()
    export_png(store, run, classes, tmp_path / "filled", "fill")
    assert np.array_equal(read_label(tmp_path / "filled" / "labels" / f"{frame_id}.png"), store.gt(frame_id))
    sources = exported_labels(store, run)  # LabelMe and PLY exports read these
    assert not sources[frame_id](frame_id)[~top].any()
    assert np.array_equal(sources[store.keyframes[0]](store.keyframes[0]), store.label(store.keyframes[0]))


def test_what_a_user_gets_is_a_setting_no_propagation_method_reads():
    """user_labels.unseen only changes what the review page and the exports show, so it lives
    apart from the evidence rule every method reads: switching it reruns no propagation job."""
    from labelprop.config.compose import compose_config
    from labelprop.propagation.config_groups import GROUPS_READ

    config = compose_config(["experiment=smoke", "user_labels.unseen=fill"])
    assert config["user_labels"] == {"unseen": "fill"} and "unseen" not in config["evidence"]
    assert all("evidence" in groups and "user_labels" not in groups for groups in GROUPS_READ.values())

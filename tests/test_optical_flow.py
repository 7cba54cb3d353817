"""Optical-flow baseline: chi2 on hand-made histograms, IoU weighting on hand-made superpixels,
transfer along a known translation, propagation order, bad input, a short synthetic run."""

import json
from dataclasses import replace

import cv2
import numpy as np
import pytest

from labelprop.classes import ClassSet
from labelprop.config.compose import compose_config
from labelprop.config.propagation import CrfConfig, OpticalFlowConfig
from labelprop.errors import InputError
from labelprop.evaluation.table2 import evaluate_run
from labelprop.io.propagated import PropagatedLabels
from labelprop.io.superpixel_files import read_superpixels, write_superpixels
from labelprop.propagation.config_groups import method_settings
from labelprop.propagation.decode import decode_labels
from labelprop.propagation.flow import dense_flow, flow_targets, to_gray
from labelprop.propagation.histograms import chi2_distance, chi2_similarity, superpixel_histograms
from labelprop.propagation.optical_flow import flow_order, flow_scores, flowed_candidates, transfer_scores
from labelprop.propagation.optical_flow_run import propagate_optical_flow
from labelprop.propagation.variant import optical_flow_variant, parse_optical_flow_variant
from labelprop.split import split_keyframes
from labelprop.superpixels.segment_sequence import segment_sequence

FLOW = OpticalFlowConfig(flow="dis", dis_preset="medium", hsv_bins=[8, 4, 4], combine="sum")
CRF = CrfConfig(potts=2.5, no_evidence="crf", max_cycles=2, band_px=3)


def test_chi2_distance_known_values_and_similarity():
    a, b = np.array([1.0, 0.0]), np.array([0.5, 0.5])
    assert chi2_distance(a, a) == 0 and chi2_distance(a, np.array([0.0, 1.0])) == 1
    assert chi2_distance(a, b) == pytest.approx(0.5 * (0.25 / 1.5 + 0.25 / 0.5))  # = 1/3
    assert chi2_similarity(a, b) == pytest.approx(2 / 3)


def test_hsv_histograms_of_hand_made_superpixels():
    rgb = np.zeros((2, 4, 3), np.uint8)
    rgb[:, :2] = (255, 0, 0)  # superpixel 0: red
    rgb[0, 2:] = (255, 0, 0)  # superpixel 1: half red, half blue
    rgb[1, 2:] = (0, 0, 255)
    segments = np.array([[0, 0, 1, 1], [0, 0, 1, 1]])
    hist = superpixel_histograms(rgb, segments, [8, 4, 4])
    red = (0 * 4 + 3) * 4 + 3  # hue 0, full saturation and value
    blue = (120 * 8 // 180 * 4 + 3) * 4 + 3  # OpenCV hue 120
    assert hist.shape == (2, 128) and hist[0, red] == 1
    assert hist[1, red] == 0.5 and hist[1, blue] == 0.5
    assert chi2_similarity(hist[0], hist[1]) == pytest.approx(2 / 3)


def test_iou_weighting_on_hand_made_superpixels():
    segments = np.repeat((np.arange(8) >= 4)[None].astype(int), 4, axis=0)  # frame k: halves of 16 px
    previous = np.repeat(np.array([0, 0, 1, 1, 1, 1, 2, 2])[None], 4, axis=0)  # k-1: 8, 16, 8 px
    labels_prev = np.array([1, 2, 3])[previous]
    zero = np.zeros((4, 8, 2), np.float32)
    cand = flowed_candidates(segments, previous, flow_targets(zero))
    iou = {(int(j), int(k)): v for j, k, v in zip(cand.current, cand.previous, cand.iou)}
    assert iou == pytest.approx({(0, 0): 8 / 16, (0, 1): 8 / 24, (1, 1): 8 / 24, (1, 2): 8 / 16})
    same = np.ones((3, 1)), np.ones((3, 1))
    f = transfer_scores(zero, segments, previous, labels_prev, np.ones((2, 1)), same[0], 4)
    np.testing.assert_allclose(f, [[0, 0.5, 1 / 3, 0], [0, 0, 1 / 3, 0.5]])
    # a colour mismatch scales the candidate's score by phi = 1 - chi2
    hist = np.array([[1.0, 0.0], [1.0, 0.0]])
    hist_prev = np.array([[0.5, 0.5], [1.0, 0.0], [1.0, 0.0]])
    f = transfer_scores(zero, segments, previous, labels_prev, hist, hist_prev, 4)
    np.testing.assert_allclose(f[0], [0, 0.5 * 2 / 3, 1 / 3, 0])
    # flow 2 px to the left: half of superpixel 0 leaves the image and still counts in |W|
    left = zero.copy()
    left[..., 0] = -2
    cand = flowed_candidates(segments, previous, flow_targets(left))
    iou = {(int(j), int(k)): v for j, k, v in zip(cand.current, cand.previous, cand.iou)}
    assert iou == pytest.approx({(0, 0): 8 / 16, (1, 1): 16 / 16})
    # two candidates of one class: sum adds them, max keeps the best
    fractions = np.array([[0, 1.0], [0, 1.0], [0, 1.0]])
    cand = flowed_candidates(segments, previous, flow_targets(zero))
    np.testing.assert_allclose(
        flow_scores(cand, np.ones((2, 1)), np.ones((3, 1)), fractions, 2, "sum")[:, 1], [5 / 6, 5 / 6]
    )
    np.testing.assert_allclose(
        flow_scores(cand, np.ones((2, 1)), np.ones((3, 1)), fractions, 2, "max")[:, 1], [0.5, 0.5]
    )
    with pytest.raises(ValueError, match="combine"):
        flow_scores(cand, np.ones((2, 1)), np.ones((3, 1)), fractions, 2, "mean")


def textured_scene(height=96, width=128, seed=0):
    """Blocks of four classes with their own colour and a smooth random texture."""
    rng = np.random.default_rng(seed)
    labels = 1 + (np.arange(height)[:, None] // 48) * 2 + (np.arange(width)[None] // 64)
    colours = np.array([[0, 0, 0], [200, 60, 40], [40, 160, 60], [50, 70, 200], [210, 200, 60]], np.float32)
    noise = cv2.GaussianBlur(rng.normal(0, 60, (height, width)).astype(np.float32), (0, 0), 2.0)
    rgb = np.clip(colours[labels] + noise[..., None], 0, 255).astype(np.uint8)
    return rgb, labels.astype(np.uint8)


def shift(image, dx, dy):
    """Content moves by (+dx, +dy): out[y, x] = image[y - dy, x - dx] (edge-replicated)."""
    return cv2.warpAffine(
        image,
        np.float32([[1, 0, dx], [0, 1, dy]]),
        image.shape[1::-1],
        flags=cv2.INTER_NEAREST,
        borderMode=cv2.BORDER_REPLICATE,
    )


@pytest.mark.parametrize("method", ["dis", "farneback"])
def test_labels_follow_a_pure_translation(method):
    dx, dy = 5, 3
    rgb_prev, labels_prev = textured_scene()
    rgb, labels_true = shift(rgb_prev, dx, dy), shift(labels_prev, dx, dy)
    flow = dense_flow(to_gray(rgb), to_gray(rgb_prev), replace(FLOW, flow=method))
    interior = (slice(12, -12), slice(12, -12))
    np.testing.assert_allclose(np.median(flow[interior].reshape(-1, 2), axis=0), [-dx, -dy], atol=0.3)
    blocks_prev = (np.arange(96)[:, None] // 16) * 8 + np.arange(128)[None] // 16  # k-1 superpixels
    blocks = shift(blocks_prev.astype(np.uint16), dx, dy).astype(np.int64)  # frame k: the same regions, moved
    hist, hist_prev = (
        superpixel_histograms(rgb, blocks, [8, 4, 4]),
        superpixel_histograms(rgb_prev, blocks_prev, [8, 4, 4]),
    )
    scores = transfer_scores(flow, blocks, blocks_prev, labels_prev, hist, hist_prev, 5)
    labels, confidence = decode_labels(scores, blocks, CRF)
    assert np.mean(labels[dy:, dx:] == labels_true[dy:, dx:]) > 0.99
    assert confidence[interior].min() > 0.5


def test_order_forward_from_each_keyframe_and_backward_before_the_first():
    frames = list("abcdefghij")
    order = flow_order(frames, ["g", "c"])
    assert order == [
        ("b", "c", "c"),
        ("a", "b", "c"),
        ("d", "c", "c"),
        ("e", "d", "c"),
        ("f", "e", "c"),
        ("h", "g", "g"),
        ("i", "h", "g"),
        ("j", "i", "g"),
    ]
    with pytest.raises(InputError, match="no propagation keyframe"):
        flow_order(frames, [])
    with pytest.raises(InputError, match="not a frame"):
        flow_order(frames, ["z"])


def test_variant_round_trip():
    name = optical_flow_variant("dis", "planes", 2.5)
    assert name == "flow_dis-sp_planes-potts2.5"
    assert parse_optical_flow_variant(name) == {"flow": "dis", "superpixels": "planes", "potts": 2.5}
    with pytest.raises(ValueError):
        parse_optical_flow_variant("poses_gt-sp_planes-potts2.5-occ_depth")


@pytest.fixture(scope="module")
def flow_run(synthetic_store, tmp_path_factory):
    config = compose_config(["experiment=smoke"])
    root = tmp_path_factory.mktemp("of")
    segment_sequence(synthetic_store, config["superpixels"], root / "sp", progress=False)
    split = split_keyframes(synthetic_store.keyframes, 0.75, 0, synthetic_store.name)
    classes = ClassSet.from_dict(config["classes"]["propagation"])
    superpixels = read_superpixels(root / "sp", synthetic_store.size)
    propagate_optical_flow(
        synthetic_store,
        split["propagate"],
        superpixels,
        method_settings(config, "optical_flow"),
        classes.palette,
        root / "out",
        info={"method": "optical_flow"},
        progress=False,
    )
    return config, root, split, classes, superpixels


def test_end_to_end_on_a_synthetic_store(synthetic_store, flow_run):
    config, root, split, classes, _ = flow_run
    out = PropagatedLabels(root / "out", synthetic_store.size)
    assert out.frames == [f for f, _, _ in flow_order(synthetic_store.frame_ids, split["propagate"])]
    assert sorted(out.frames) == sorted(f for f in synthetic_store.frame_ids if f not in split["propagate"])
    manifest = json.loads((root / "out" / "manifest.json").read_text())
    first = manifest["frames"][out.frames[0]]
    assert first["previous"] in synthetic_store.frame_ids and first["keyframes"][0] in split["propagate"]
    confusions = evaluate_run(synthetic_store, out, split, len(classes))
    dense = confusions["dense"]
    assert np.trace(dense[1:, 1:]) / dense[1:].sum() > 0.6  # most pixels keep their class along the chain
    assert out.confidence(out.frames[0]).max() > 0


def test_bad_input_names_the_problem_and_writes_nothing(synthetic_store, flow_run, tmp_path, tmp_path_factory):
    config, root, split, classes, superpixels = flow_run
    params = method_settings(config, "optical_flow")
    with pytest.raises(ValueError, match="optical_flow.flow must be one of"):
        propagate_optical_flow(
            synthetic_store,
            split["propagate"],
            superpixels,
            replace(params, optical_flow=replace(params.optical_flow, flow="tvl1")),
            classes.palette,
            tmp_path / "a",
            progress=False,
        )
    with pytest.raises(InputError, match="class id .* outside the class set"):
        propagate_optical_flow(
            synthetic_store,
            split["propagate"],
            superpixels,
            params,
            classes.palette[:2],
            tmp_path / "b",
            progress=False,
        )
    partial = tmp_path_factory.mktemp("partial") / "sp"
    write_superpixels(
        partial,
        {f: superpixels[f] for f in superpixels.frame_ids if f != PropagatedLabels(root / "out").frames[-1]},
        {"method": "truncated"},
    )
    with pytest.raises(InputError, match="no superpixels for frame"):
        propagate_optical_flow(
            synthetic_store,
            split["propagate"],
            read_superpixels(partial, synthetic_store.size),
            params,
            classes.palette,
            tmp_path / "c",
            progress=False,
        )
    assert not any(tmp_path.iterdir())


def test_the_flow_chain_gives_each_frame_its_evidence_mask(synthetic_store, flow_run):
    """Pixels whose flow chain reaches an annotated keyframe pixel have evidence; the manifest
    gives each frame's unlabelled share."""
    _, root, _, _, _ = flow_run
    out = PropagatedLabels(root / "out", synthetic_store.size)
    shares = [out.unlabelled(f) for f in out.frames]
    assert all(0.0 <= share < 0.5 for share in shares)
    assert float(np.mean(out.evidence(out.frames[0]))) == pytest.approx(1.0 - shares[0], abs=1e-4)

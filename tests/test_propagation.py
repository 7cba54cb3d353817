"""Projection propagation: unary on a known case, z-buffer occlusion, decoding, bad input, end to end."""

import json
import shutil
from dataclasses import replace

import numpy as np
import pytest
from PIL import Image

from labelprop.classes import ClassSet
from labelprop.config.compose import compose_config
from labelprop.config.propagation import CrfConfig, ProjectionConfig
from labelprop.errors import InputError
from labelprop.evaluation.table2 import evaluate_run, propagation_table
from labelprop.geometry import Intrinsics
from labelprop.io import FrameStore
from labelprop.io.propagated import PropagatedLabels
from labelprop.io.superpixel_files import read_superpixels
from labelprop.propagation.config_groups import method_settings
from labelprop.propagation.decode import decode_labels
from labelprop.propagation.keyframes import propagation_sources
from labelprop.propagation.projection import LabelledCloud, keyframe_cloud, keyframe_fractions, project_votes
from labelprop.propagation.propagate import propagate_projection
from labelprop.propagation.variant import parse_variant, projection_variant
from labelprop.split import split_keyframes
from labelprop.superpixels.segment_sequence import segment_sequence

INTR = Intrinsics(8, 6, 4.0, 4.0, 3.5, 2.5)
PROJECTION = ProjectionConfig(occlusion="depth", depth_tolerance_m=0.05, depth_tolerance_rel=0.03)
CRF = CrfConfig(potts=2.5, no_evidence="crf", max_cycles=2, band_px=1)


def pose_x(x):
    pose = np.eye(4)
    pose[0, 3] = x
    return pose


def halves():
    labels = np.ones((6, 8), np.uint8)
    labels[:, 4:] = 2
    return labels


def test_unary_known_answer_one_pixel_shift_and_two_keyframe_average():
    depth = np.full((6, 8), 2.0, np.float32)
    segments = (np.arange(8)[None, :] >= 4).repeat(6, 0).astype(np.int32)
    cloud = keyframe_cloud("kf", depth, halves(), np.eye(4), INTR)
    # camera moved by z / fx = 0.5 m to the right: the wall shifts one pixel to the left
    shifted = keyframe_fractions(cloud, pose_x(0.5), depth, segments, INTR, PROJECTION, 3)
    np.testing.assert_allclose(shifted, [[0, 0.75, 0.25], [0, 0, 0.75]])
    same = keyframe_fractions(cloud, np.eye(4), depth, segments, INTR, PROJECTION, 3)
    np.testing.assert_allclose(same, [[0, 1, 0], [0, 0, 1]])
    labels, confidence = decode_labels((shifted + same) / 2, segments, CRF)
    np.testing.assert_array_equal(labels, halves())
    np.testing.assert_allclose(confidence[:, :4], 0.875)
    np.testing.assert_allclose(confidence[:, 4:], 0.875)


def test_unlabelled_keyframe_pixels_do_not_vote():
    labels = halves()
    labels[:, :2] = 0
    cloud = keyframe_cloud("kf", np.full((6, 8), 2.0, np.float32), labels, np.eye(4), INTR)
    segments = np.zeros((6, 8), np.int32)
    f = keyframe_fractions(cloud, np.eye(4), np.full((6, 8), 2.0, np.float32), segments, INTR, PROJECTION, 3)
    np.testing.assert_allclose(f, [[0, 2 / 8, 4 / 8]])


def occlusion_cloud():
    # two points on the principal ray of a camera at the origin: a near object (class 2) hides the wall (class 1)
    return LabelledCloud("kf", np.array([[0.0, 0.0, 1.0], [0.0, 0.0, 2.0]], np.float32), np.array([2, 1], np.uint8))


def test_zbuffer_keeps_the_nearest_point_and_the_paper_mode_keeps_both():
    depth = np.full((6, 8), 1.0, np.float32)
    centre = 3 * 8 + 4  # x = y = 0 lands on (cx, cy) = (3.5, 2.5), i.e. pixel (u=4, v=3)
    pixels, labels, multiple = project_votes(
        occlusion_cloud(), np.eye(4), depth, INTR, replace(PROJECTION, occlusion="zbuffer")
    )
    assert not multiple and pixels.tolist() == [centre] and labels.tolist() == [2]
    pixels, labels, multiple = project_votes(
        occlusion_cloud(), np.eye(4), depth, INTR, replace(PROJECTION, occlusion="none")
    )
    assert multiple and sorted(labels.tolist()) == [1, 2] and set(pixels.tolist()) == {centre}
    segments = np.zeros((6, 8), np.int32)
    f = keyframe_fractions(
        occlusion_cloud(), np.eye(4), depth, segments, INTR, replace(PROJECTION, occlusion="none"), 3
    )
    np.testing.assert_allclose(f, [[0, 1 / 48, 1 / 48]])


def test_depth_test_drops_a_nearest_point_that_frame_depth_contradicts():
    depth = np.full((6, 8), 2.0, np.float32)  # frame k measures the wall: the near object has gone
    pixels, labels, _ = project_votes(occlusion_cloud(), np.eye(4), depth, INTR, PROJECTION)
    assert len(pixels) == 0
    pixels, labels, _ = project_votes(occlusion_cloud(), np.eye(4), np.full((6, 8), 1.02, np.float32), INTR, PROJECTION)
    assert labels.tolist() == [2]


def test_no_evidence_unknown_or_crf_choice():
    segments = np.zeros((6, 8), np.int32)
    segments[:, 6:] = 1
    scores = np.array([[0, 0.9, 0], [0, 0, 0]])
    for mode, expected in (("unknown", 0), ("crf", 1)):
        labels, confidence = decode_labels(scores, segments, replace(CRF, no_evidence=mode, band_px=0))
        assert np.all(labels[:, :6] == 1) and np.all(labels[:, 6:] == expected)
        assert np.all(confidence[:, 6:] == 0)
    labels, confidence = decode_labels(np.zeros((2, 3)), segments, CRF)
    assert labels.max() == 0 and confidence.max() == 0


def test_sources_nearest_keyframes_and_ends():
    frames = [f"{i:03d}" for i in range(8)]
    sources = propagation_sources(frames, ["002", "005"])
    assert sources["000"] == ["002"] and sources["003"] == ["002", "005"] and sources["007"] == ["005"]
    assert "002" not in sources and len(sources) == 6
    with pytest.raises(InputError, match="no propagation keyframe: frame 000"):
        propagation_sources(frames, [])


def test_variant_round_trip():
    name = projection_variant("gt", "planes", 2.5, "depth")
    assert name == "poses_gt-sp_planes-potts2.5-occ_depth"
    assert parse_variant(name) == {"poses": "gt", "superpixels": "planes", "potts": 2.5, "occlusion": "depth"}
    with pytest.raises(ValueError):
        parse_variant("potts2.5")


@pytest.fixture(scope="module")
def propagated(synthetic_store, tmp_path_factory):
    config = compose_config(["experiment=smoke"])
    root = tmp_path_factory.mktemp("prop")
    segment_sequence(synthetic_store, config["superpixels"], root / "sp", progress=False)
    split = split_keyframes(synthetic_store.keyframes, 0.75, 0, synthetic_store.name)
    classes = ClassSet.from_dict(config["classes"]["propagation"])
    propagate_projection(
        synthetic_store,
        split["propagate"],
        synthetic_store.poses_gt(),
        read_superpixels(root / "sp", synthetic_store.size),
        method_settings(config, "projection"),
        classes.palette,
        root / "out",
        progress=False,
    )
    return root, split, classes, config


@pytest.mark.parametrize("max_cycles", [1, 2])
def test_the_fast_crf_labels_the_smoke_frames_as_the_plain_one(
    synthetic_store, propagated, tmp_path, monkeypatch, max_cycles
):
    """The fixed-pixel reduction of labelprop.crf.potts is exact: the smoke sequence propagated
    with it and with the plain alpha-expansion (tests/plain_potts.py) gets the same labels."""
    import labelprop.propagation.decode as decode
    from plain_potts import plain_alpha_expansion

    root, split, classes, config = propagated
    settings = method_settings(config, "projection")
    params = replace(settings, crf=replace(settings.crf, max_cycles=max_cycles))
    superpixels = read_superpixels(root / "sp", synthetic_store.size)
    runs = {}
    for name, solver in (("fast", decode.alpha_expansion), ("plain", plain_alpha_expansion)):
        monkeypatch.setattr(decode, "alpha_expansion", solver)
        propagate_projection(
            synthetic_store,
            split["propagate"],
            synthetic_store.poses_gt(),
            superpixels,
            params,
            classes.palette,
            tmp_path / name,
            progress=False,
        )
        runs[name] = PropagatedLabels(tmp_path / name, synthetic_store.size)
    assert runs["fast"].frames == runs["plain"].frames
    for frame_id in runs["fast"].frames:
        assert np.array_equal(runs["fast"].labels(frame_id), runs["plain"].labels(frame_id)), frame_id


def test_end_to_end_on_a_synthetic_store(synthetic_store, propagated):
    root, split, classes, _ = propagated
    out = PropagatedLabels(root / "out", synthetic_store.size)
    expected = [f for f in synthetic_store.frame_ids if f not in split["propagate"]]
    assert out.frames == expected and set(split["evaluate"]) <= set(out.frames)
    with Image.open(root / "out" / "labels" / f"{expected[0]}.png") as image:
        assert image.mode == "P" and image.getpalette()[3:6] == list(classes.colors[1])
    confusions = evaluate_run(synthetic_store, out, split, len(classes))
    table = propagation_table(
        [
            {
                "sequence": synthetic_store.name,
                "method": "projection_paper",
                "variant": "v",
                "protocol": p,
                "confusion": c,
            }
            for p, c in confusions.items()
        ],
        classes.names,
    )
    dense = table[(table.protocol == "dense") & (table.sequence == "mean")].iloc[0]
    assert dense["global"] > 75 and dense["paper_global"] == 96.1
    assert 0 < dense["mean_iou"] <= dense["average_per_class"] + 1e-9
    manifest = json.loads((root / "out" / "manifest.json").read_text())
    assert all(0 < d["evidence"] <= 1 for d in manifest["frames"].values())


def test_bad_input_label_size_and_missing_pose(synthetic_store, propagated, tmp_path):
    root, split, classes, config = propagated
    sp = read_superpixels(root / "sp", synthetic_store.size)
    poses = dict(synthetic_store.poses_gt())
    keyframe = split["propagate"][1]
    del poses[keyframe]
    with pytest.raises(InputError, match=f"no pose for keyframe {keyframe}"):
        propagate_projection(
            synthetic_store,
            split["propagate"],
            poses,
            sp,
            method_settings(config, "projection"),
            classes.palette,
            tmp_path / "a",
            progress=False,
        )
    assert not (tmp_path / "a").exists()
    copy = tmp_path / "store"
    shutil.copytree(synthetic_store.root, copy)
    label = copy / "labels" / f"{split['propagate'][0]}.png"
    Image.fromarray(np.zeros((10, 10), np.uint8), mode="L").save(label)
    with pytest.raises(InputError, match=split["propagate"][0]):
        propagate_projection(
            FrameStore(copy),
            split["propagate"],
            synthetic_store.poses_gt(),
            sp,
            method_settings(config, "projection"),
            classes.palette,
            tmp_path / "b",
            progress=False,
        )
    assert not (tmp_path / "b").exists()
    with pytest.raises(InputError, match="no propagation keyframe"):
        propagate_projection(
            synthetic_store,
            [],
            synthetic_store.poses_gt(),
            sp,
            method_settings(config, "projection"),
            classes.palette,
            tmp_path / "c",
            progress=False,
        )


def test_projection_labels_only_the_scored_frames_and_table_ii_scores_the_same_frames(
    synthetic_store, propagated, tmp_path
):
    from labelprop.propagation.keyframes import scored_frames

    root, split, classes, config = propagated
    ids = synthetic_store.frame_ids
    scored = scored_frames(ids, split["propagate"], split["evaluate"], 3)
    assert set(split["evaluate"]) <= set(scored) and not set(split["propagate"]) & set(scored)
    assert all(ids.index(f) % 3 == 0 or f in split["evaluate"] for f in scored)
    sp = read_superpixels(root / "sp", synthetic_store.size)
    propagate_projection(
        synthetic_store,
        split["propagate"],
        synthetic_store.poses_gt(),
        sp,
        method_settings(config, "projection"),
        classes.palette,
        tmp_path / "every3",
        progress=False,
        targets=scored,
    )
    subset = PropagatedLabels(tmp_path / "every3", synthetic_store.size)
    full = PropagatedLabels(root / "out", synthetic_store.size)
    assert subset.frames == scored
    # the same frames, the same labels, whichever run they come from
    assert all(np.array_equal(subset.labels(f), full.labels(f)) for f in scored)
    for name in ("keyframes", "dense"):
        assert np.array_equal(
            evaluate_run(synthetic_store, subset, split, len(classes), 3)[name],
            evaluate_run(synthetic_store, full, split, len(classes), 3)[name],
        )
    with pytest.raises(InputError, match="every 1-th frame the table scores"):
        evaluate_run(synthetic_store, subset, split, len(classes), 1)
    with pytest.raises(ValueError, match="frame_every"):
        scored_frames(ids, split["propagate"], split["evaluate"], 0)


def test_every_projected_frame_has_its_evidence_mask(synthetic_store, propagated):
    root, _, _, _ = propagated
    out = PropagatedLabels(root / "out", synthetic_store.size)
    for frame_id in out.frames:
        evidence = out.evidence(frame_id)
        assert evidence.shape == synthetic_store.size[::-1]
        assert float(np.mean(evidence)) == pytest.approx(1.0 - out.unlabelled(frame_id), abs=1e-4)

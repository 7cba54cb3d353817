"""Segment features, the probabilistic SVM, training protocols and semantic transfer."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from labelprop.config.mapping import MappingClassifierConfig, MappingFeaturesConfig
from labelprop.errors import InputError
from labelprop.geometry import Intrinsics
from labelprop.semantics.classifier import load_classifier, save_classifier, train_classifier
from labelprop.semantics.features import N_FEATURES, feature_names, segment_features, segment_majority
from labelprop.semantics.sequence import SegmentTable, SequenceFeatures, read_features, write_features
from labelprop.semantics.training_sets import effective_protocol, training_set
from labelprop.semantics.training_sets import test_frames as scored_frames
from labelprop.semantics.transfer import transfer_frame, transfer_sequence

INTR = Intrinsics(80, 60, 60.0, 60.0, 39.5, 29.5)
FEATURES = MappingFeaturesConfig()  # the schema's depth range and normal step
NAMES = feature_names()


def column(name: str) -> int:
    return NAMES.index(name)


def halves() -> np.ndarray:
    segments = np.ones((60, 80), np.int64)
    segments[:, 40:] = 2
    return segments


def wall_pose(height: float = 1.5) -> np.ndarray:
    """Camera at `height` looking along world +x (camera x -> world -y, camera y -> world -z)."""
    pose = np.eye(4)
    pose[:3, :3] = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])
    pose[2, 3] = height
    return pose


def floor_pose(height: float = 2.0) -> np.ndarray:
    """Camera at `height` looking straight down (camera z -> world -z)."""
    pose = np.eye(4)
    pose[:3, :3] = np.diag([1.0, -1.0, -1.0])
    pose[2, 3] = height
    return pose


def test_feature_shapes_and_names():
    color = np.full((60, 80, 3), 128, np.uint8)
    ids, features = segment_features(
        color, np.full((60, 80), 2.0, np.float32), halves(), INTR, wall_pose(), 0.0, FEATURES
    )
    assert ids.tolist() == [1, 2]
    assert features.shape == (2, N_FEATURES) and len(NAMES) == N_FEATURES
    assert np.all(np.isfinite(features))
    np.testing.assert_allclose(features[:, column("gradient[0]")], 0.0, atol=1e-6)  # uniform colour: no texture


def test_wall_features_known_values():
    color = np.zeros((60, 80, 3), np.uint8)
    color[:, :40] = (255, 255, 255)
    ids, f = segment_features(color, np.full((60, 80), 2.0, np.float32), halves(), INTR, wall_pose(1.5), 0.0, FEATURES)
    np.testing.assert_allclose(f[:, column("log_area_fraction")], np.log(0.5), atol=1e-6)
    np.testing.assert_allclose(f[:, column("valid_depth_fraction")], 1.0)
    np.testing.assert_allclose(f[:, column("depth[0]")], 2.0, atol=1e-5)  # mean depth
    np.testing.assert_allclose(f[:, column("depth[1]")], 0.0, atol=1e-3)  # depth std
    np.testing.assert_allclose(f[:, column("height[0]")], 1.5, atol=0.02)  # mean height above the floor
    np.testing.assert_allclose(f[:, column("plane_normal_up")], 0.0, atol=1e-3)  # a vertical plane
    np.testing.assert_allclose(f[:, column("normal_up[0]")], 0.0, atol=1e-3)
    np.testing.assert_allclose(f[:, column("planarity[0]")], 0.0, atol=1e-6)  # flat
    np.testing.assert_allclose(f[0, column("lab_mean[0]")], 1.0, atol=1e-3)  # white: L = 100
    np.testing.assert_allclose(f[1, column("lab_mean[0]")], 0.0, atol=1e-3)  # black
    assert np.all(f[:, column("gradient[0]")] > 0)  # both halves touch the black-white edge


def test_floor_faces_up_at_floor_height():
    ids, f = segment_features(
        np.full((60, 80, 3), 90, np.uint8),
        np.full((60, 80), 2.0, np.float32),
        halves(),
        INTR,
        floor_pose(2.0),
        0.0,
        FEATURES,
    )
    np.testing.assert_allclose(f[:, column("normal_up[0]")], 1.0, atol=1e-3)  # oriented to the camera: up
    np.testing.assert_allclose(f[:, column("plane_normal_up")], 1.0, atol=1e-3)
    np.testing.assert_allclose(f[:, column("height[0]")], 0.0, atol=1e-4)
    np.testing.assert_allclose(f[:, column("normal_up_histogram[4]")], 1.0)  # every normal in the top bin


def test_missing_depth_gives_zero_geometry():
    depth = np.full((60, 80), 2.0, np.float32)
    depth[:, 40:] = 0.0
    _, f = segment_features(np.full((60, 80, 3), 90, np.uint8), depth, halves(), INTR, wall_pose(), 0.0, FEATURES)
    assert f[1, column("valid_depth_fraction")] == 0.0
    assert f[1, column("depth[0]")] == 0.0 and f[1, column("extent[0]")] == 0.0


def test_segment_majority():
    labels = np.zeros((60, 80), np.uint8)
    labels[:, :30] = 3
    labels[:, 30:] = 5
    majority, purity = segment_majority(halves(), labels, np.array([1, 2]), 13)
    assert majority.tolist() == [3, 5]
    np.testing.assert_allclose(purity, [0.75, 1.0])


def blobs(n_per_class=40, seed=0):
    rng = np.random.default_rng(seed)
    centres = {1: (0.0, 0.0), 2: (5.0, 0.0), 4: (0.0, 5.0)}
    x = np.concatenate([rng.normal(c, 0.5, (n_per_class, 2)) for c in centres.values()])
    y = np.repeat(list(centres), n_per_class)
    return x.astype(np.float32), y


PARAMS = MappingClassifierConfig(max_train_segments=1000)


def test_classifier_probabilities(tmp_path):
    x, y = blobs()
    classifier = train_classifier(
        x, np.where(np.arange(len(y)) % 10 == 0, 0, y), 5, PARAMS
    )  # some unknown rows are skipped
    probs = classifier.predict_proba(np.array([[0.0, 0.0], [5.0, 0.0], [0.0, 5.0]], np.float32))
    assert probs.shape == (3, 5)
    np.testing.assert_allclose(probs.sum(axis=1), 1.0, rtol=1e-5)
    assert probs.argmax(axis=1).tolist() == [0, 1, 3]  # class ids 1, 2, 4
    assert np.all(probs[:, [2, 4]] == 0)  # classes 3 and 5 never trained
    save_classifier(tmp_path / "c.pkl", classifier)
    np.testing.assert_array_equal(
        load_classifier(tmp_path / "c.pkl").predict_proba(x[:5]), classifier.predict_proba(x[:5])
    )


def test_classifier_is_deterministic():
    x, y = blobs(seed=3)
    a = train_classifier(x, y, 4, replace(PARAMS, max_train_segments=60)).predict_proba(x)
    b = train_classifier(x, y, 4, replace(PARAMS, max_train_segments=60)).predict_proba(x)
    np.testing.assert_array_equal(a, b)


def test_classifier_bad_input(tmp_path):
    with pytest.raises(InputError, match="no training segment"):
        train_classifier(np.zeros((4, 2), np.float32), np.zeros(4, np.int64), 5, PARAMS)
    with pytest.raises(InputError, match="mapping_classifier"):
        load_classifier(tmp_path / "missing.pkl")
    (tmp_path / "bad.pkl").write_bytes(b"not a pickle")
    with pytest.raises(InputError, match="unreadable"):
        load_classifier(tmp_path / "bad.pkl")


def test_transfer_equation():
    ids = np.array([3, 7, 9])
    scores = np.array([[0.6, 0.4], [0.2, 0.8], [0.5, 0.5]], np.float32)
    prev_ids = np.array([3, 5, 7])
    prev = np.array([[0.0, 1.0], [1.0, 0.0], [1.0, 0.0]], np.float32)
    # 3 came from frame t (transferred); 7 exists in t but got a new id meaning (not inherited); 9 is new.
    out = transfer_frame(ids, scores, prev_ids, prev, inherited=np.array([3]), c=0.5)
    np.testing.assert_allclose(out[0], np.array([0.6, 0.4 + 0.5]) / 1.5, rtol=1e-6)
    np.testing.assert_allclose(out[1:], scores[1:], rtol=1e-6)


def test_transfer_sequence_chains_frames():
    frames = [
        (np.array([1]), np.array([[1.0, 0.0]], np.float32)),
        (np.array([1]), np.array([[0.0, 1.0]], np.float32)),
        (np.array([1]), np.array([[0.0, 1.0]], np.float32)),
    ]
    out = transfer_sequence(frames, [np.zeros(0), np.array([1]), np.array([1])], c=1.0)
    np.testing.assert_allclose(out[1][0], [0.5, 0.5])
    np.testing.assert_allclose(out[2][0], [0.25, 0.75])  # (0,1) + (0.5,0.5), normalised
    assert transfer_sequence(frames, [np.zeros(0)] * 3, c=1.0)[2][0].tolist() == [0.0, 1.0]


def table(frames, gt, key, offset=0.0):
    n = len(frames)
    return SegmentTable(
        np.asarray(frames),
        np.arange(n) + 1,
        np.full((n, N_FEATURES), offset, np.float32),
        np.asarray(gt),
        np.asarray(key),
    )


def scenes():
    a = table([0, 1, 2, 3], [1, 2, 1, 2], [1, -1, -1, 2], 1.0)
    b = table([0, 1], [3, 3], [-1, 3], 2.0)

    def make(t):
        return SequenceFeatures({"independent": t, "consistent": t}, np.ones((4, 2, 2), np.uint32), 0.0)

    return {"a": make(a), "b": make(b)}


def test_training_protocols():
    data = scenes()
    x, y = training_set(data, "a", "leave_one_scene_out", 1)
    assert y.tolist() == [3, 3] and np.all(x == 2.0)  # only scene b
    x, y = training_set(data, "b", "leave_one_scene_out", 2)
    assert y.tolist() == [1, 1]  # scene a, every second frame
    x, y = training_set(data, "a", "keyframes", 1)
    assert sorted(y.tolist()) == [1, 2, 3]
    assert effective_protocol("leave_one_scene_out", 1) == "keyframes"
    assert scored_frames(4, [0, 3], "leave_one_scene_out", 2) == [0, 1, 2, 3]
    assert scored_frames(4, [0, 3], "keyframes", 2) == [1, 2]
    with pytest.raises(InputError, match="protocol"):
        effective_protocol("random", 2)


def test_features_round_trip(tmp_path):
    data = scenes()["a"]
    write_features(tmp_path / "f.npz", data)
    back = read_features(tmp_path / "f.npz")
    np.testing.assert_array_equal(back.tables["consistent"].features, data.tables["consistent"].features)
    np.testing.assert_array_equal(back.independent_labels, data.independent_labels)
    with pytest.raises(InputError, match="mapping_features"):
        read_features(tmp_path / "missing.npz")
    (tmp_path / "bad.npz").write_bytes(b"junk")
    with pytest.raises(InputError, match="unreadable"):
        read_features(tmp_path / "bad.npz")


def test_room_features_train_only_on_every_strided_frame_and_round_trip(synthetic_store, tmp_path):
    """A training room's features: independent segments of frames 0, 3, 6, 9, labelled by the
    dense ground truth, no consistent table and no segment maps; they read back and train."""
    from labelprop.semantics.sequence import room_features

    store = synthetic_store
    params = MappingFeaturesConfig(min_depth_m=0.1, max_depth_m=10.0, normal_step=3, floor_height=0.0)
    felzenszwalb = {"scale": 300.0, "sigma": 0.8, "min_size": 100}
    data = room_features(store, store.poses_gt(), params, felzenszwalb, 8, frame_stride=3, progress=False)
    table = data.tables["independent"]
    assert sorted(set(table.frame.tolist())) == [0, 3, 6, 9]
    assert len(data.tables["consistent"].frame) == 0 and data.independent_labels.shape[0] == 0
    assert (table.gt > 0).any()
    write_features(tmp_path / "room.npz", data)
    back = read_features(tmp_path / "room.npz")
    np.testing.assert_array_equal(back.tables["independent"].features, table.features)
    x, y = training_set({"scene": scenes()["a"], "room": back}, "scene", "leave_one_scene_out", 3)
    assert len(y) == len(table.gt)  # the held-out scene trains on the room alone, all of its rows

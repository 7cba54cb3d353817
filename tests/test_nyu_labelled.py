"""Paper 2's NYU protocol: gravity from normals, splits.mat, labelled-set features and the
Table 2 confusion on held-out images, on rendered rooms written in NYU's real file formats."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from labelprop.classes import ClassSet
from labelprop.config.compose import compose_config
from labelprop.config.mapping import MappingClassifierConfig, MappingFeaturesConfig
from labelprop.config.structured import structured
from labelprop.errors import InputError
from labelprop.evaluation.mapping_table2 import pixel_accuracy
from labelprop.segmentation.graph_segments import segment_frame
from labelprop.semantics.classifier import train_classifier
from labelprop.semantics.features import feature_names
from labelprop.semantics.gravity import CAMERA_UP, gravity_aligned_pose, gravity_up
from labelprop.semantics.nyu_labelled import (
    held_out_confusion,
    labelled_set_features,
    read_labelled_set,
    read_splits,
    write_labelled_set,
)
from nyu_files import camera_rotation, write_room_set, write_splits


def surface_normals(rotation, rng, n=600):
    """Camera-frame normals of floor (up) and two walls, with noise and 20 % clutter."""
    world = np.concatenate(
        [
            np.tile([0.0, 0.0, 1.0], (n, 1)),
            np.tile([0.0, -1.0, 0.0], (n // 2, 1)),
            np.tile([1.0, 0.0, 0.0], (n // 2, 1)),
            rng.normal(size=(n // 2, 3)),
        ]
    )
    world += rng.normal(0.0, 0.05, world.shape)
    world /= np.linalg.norm(world, axis=1, keepdims=True)
    return world @ rotation  # world -> camera: R^T n, row-wise


def test_gravity_recovers_a_tilted_camera_up_axis():
    rng = np.random.default_rng(0)
    for pitch, roll in [(0.0, 0.0), (25.0, 8.0), (40.0, -12.0)]:
        rotation = camera_rotation(pitch, roll)
        truth = rotation.T @ np.array([0.0, 0.0, 1.0])
        found = gravity_up(surface_normals(rotation, rng))
        assert np.degrees(np.arccos(np.clip(found @ truth, -1, 1))) < 1.0
    assert gravity_up(np.zeros((5, 3))) @ CAMERA_UP == pytest.approx(1.0)


def test_gravity_aligned_pose_is_a_rotation_with_up_as_world_z():
    up = np.array([0.1, -0.9, 0.3])
    up /= np.linalg.norm(up)
    pose = gravity_aligned_pose(up)
    rotation = pose[:3, :3]
    np.testing.assert_allclose(rotation @ rotation.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(rotation) == pytest.approx(1.0)
    np.testing.assert_allclose(rotation @ up, [0.0, 0.0, 1.0], atol=1e-12)


def test_splits_round_trip_and_errors(tmp_path):
    path = tmp_path / "splits.mat"
    write_splits(path, [0, 2, 3], [1, 4])
    train, test = read_splits(path, 5)
    assert train.tolist() == [0, 2, 3] and test.tolist() == [1, 4]
    with pytest.raises(InputError, match="testNdxs must hold 1-based indices into the 4"):
        read_splits(path, 4)
    write_splits(path, [0, 1], [1])
    with pytest.raises(InputError, match="share images"):
        read_splits(path, 5)
    (tmp_path / "bad.mat").write_bytes(b"not a mat file at all")
    with pytest.raises(InputError, match="bad.mat"):
        read_splits(tmp_path / "bad.mat", 5)
    with pytest.raises(InputError, match="missing"):
        read_splits(tmp_path / "absent.mat", 5)


@pytest.fixture(scope="module")
def room_set(tmp_path_factory):
    folder = tmp_path_factory.mktemp("nyu")
    mat, splits = write_room_set(folder, 9)
    config = compose_config([])
    classes = ClassSet.from_dict(config["classes"]["mapping"])
    felzenszwalb = config["segmentation"]["felzenszwalb"]
    features = structured(MappingFeaturesConfig, config["mapping"]["features"], "mapping.features")
    stride = config["mapping"]["classifier"]["nyu_image_stride"]
    data = labelled_set_features(mat, splits, classes, felzenszwalb, features, stride, progress=False)
    return folder, classes, felzenszwalb, config, data


def test_labelled_set_features_follow_the_splits(room_set, tmp_path):
    _, classes, _, _, data = room_set
    assert sorted(set(data.train_image.tolist())) == list(range(6)) and sorted(set(data.test_image.tolist())) == [
        6,
        7,
        8,
    ]
    assert data.test_counts.shape == (len(data.test_features), len(classes))
    assert data.test_counts.sum() == 3 * 96 * 72  # every test pixel is in exactly one segment
    wall, floor, picture = (classes.id_of(n) for n in ("wall", "floor", "picture"))
    assert {wall, floor, picture} <= set(data.train_labels.tolist())
    # height above the floor: floor segments near 0, wall segments well above it
    height = data.train_features[:, feature_names().index("height[0]")]  # mean height of the segment
    assert np.median(height[data.train_labels == floor]) < 0.1 < 0.5 < np.median(height[data.train_labels == wall])
    write_labelled_set(tmp_path / "f.npz", data)
    back = read_labelled_set(tmp_path / "f.npz")
    np.testing.assert_array_equal(back.test_counts, data.test_counts)
    np.testing.assert_array_equal(back.train_features, data.train_features)


def test_held_out_confusion_counts_every_test_pixel_once(room_set):
    folder, classes, felzenszwalb, config, data = room_set
    classifier = structured(MappingClassifierConfig, config["mapping"]["classifier"], "mapping.classifier")
    params = replace(classifier, calibration_folds=2)
    classifier = train_classifier(data.train_features, data.train_labels, len(classes) - 1, params)
    confusion = held_out_confusion(classifier, data)
    # brute force: paint each test image with its segments' predictions and count pixels
    from labelprop.datasets.nyu import LabeledMat
    from labelprop.labelme.polygons import class_ids

    mat = LabeledMat(folder / "nyu_depth_v2_labeled.mat")
    table = mat.class_table(class_ids(mat.names, classes))
    predicted = classifier.predict_proba(data.test_features).argmax(axis=1) + 1
    expected = np.zeros_like(confusion)
    for image in (6, 7, 8):
        segments = segment_frame(
            mat.image(image), felzenszwalb["scale"], felzenszwalb["sigma"], felzenszwalb["min_size"]
        )
        painted = predicted[data.test_image == image][np.searchsorted(np.unique(segments), segments)]
        np.add.at(expected, (mat.class_labels(image, table), painted), 1)
    expected[0] = 0  # unknown ground truth is not scored
    np.testing.assert_array_equal(confusion, expected)
    assert pixel_accuracy(confusion) > 0.9  # floor, wall and picture are easy to tell apart


def test_nyu_protocol_needs_both_paths():
    from labelprop.config.compose import ConfigError

    with pytest.raises(ConfigError, match="nyu_splits_mat"):
        compose_config(["mapping.classifier.protocol=nyu_labelled", "mapping.classifier.nyu_labelled_mat=/x.mat"])

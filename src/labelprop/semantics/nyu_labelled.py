"""Paper 2's classifier protocol on NYU Depth v2's labelled set: the SVM trains on the segments
of the 795 training images and Table 2 scores it on the 654 test images (the official
`splits.mat`), before the same classifier labels every mapping scene.

The labelled images have no poses, so each image's gravity direction is estimated from its
surface normals (labelprop.semantics.gravity) and its floor is the low percentile of its
heights, as for a sequence: the features then mean the same as on posed scenes. A test image is
kept as per-segment ground-truth pixel counts, which give Table 2's pixel confusion exactly for
any classifier without storing the segment maps.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from tqdm import tqdm

from labelprop.classes import ClassSet
from labelprop.config.mapping import MappingFeaturesConfig
from labelprop.datasets.nyu import LabeledMat, color_intrinsics
from labelprop.errors import InputError
from labelprop.io.artifacts import open_artifact
from labelprop.io.atomic import atomic_savez
from labelprop.labelme.polygons import class_ids
from labelprop.segmentation.graph_segments import felzenszwalb_segments
from labelprop.semantics.features import (
    N_FEATURES,
    estimate_floor_height,
    pixel_normals,
    segment_class_counts,
    segment_features,
    world_points,
)
from labelprop.semantics.gravity import gravity_aligned_pose, gravity_up
from labelprop.semantics.sequence import felzenszwalb_settings

SPLIT_KEYS = ("trainNdxs", "testNdxs")


def read_splits(path: str | Path, n_images: int) -> tuple[np.ndarray, np.ndarray]:
    """0-based (train, test) image indices from NYU's splits.mat (1-based MATLAB vectors)."""
    path = Path(path)
    if not path.is_file():
        raise InputError(path, "NYU splits file is missing (splits.mat with trainNdxs and testNdxs)")
    data = _read_mat(path)
    missing = [key for key in SPLIT_KEYS if key not in data]
    if missing:
        raise InputError(path, f"lacks {missing}: not NYU Depth v2's splits.mat")
    train, test = (np.asarray(data[key], dtype=np.int64).ravel() - 1 for key in SPLIT_KEYS)
    for name, indices in zip(SPLIT_KEYS, (train, test)):
        if indices.size == 0 or indices.min() < 0 or indices.max() >= n_images:
            raise InputError(path, f"{name} must hold 1-based indices into the {n_images} labelled images")
    if np.intersect1d(train, test).size:
        raise InputError(path, "trainNdxs and testNdxs share images")
    return train, test


def _read_mat(path: Path) -> dict:
    import h5py
    import scipy.io

    try:
        return scipy.io.loadmat(path)
    except NotImplementedError:  # MATLAB v7.3 files are HDF5
        pass
    except (ValueError, OSError, IndexError, TypeError) as exc:  # scipy's errors on a foreign or truncated file
        raise InputError(path, f"not a readable MATLAB file ({exc or type(exc).__name__})") from exc
    try:
        with h5py.File(path, "r") as h5:
            return {key: np.asarray(h5[key]) for key in SPLIT_KEYS if key in h5}
    except OSError as exc:
        raise InputError(path, f"not a readable MATLAB v7.3 file ({exc})") from exc


@dataclass
class LabelledSetFeatures:
    """Segments of the training images (features, majority class) and of the test images
    (features, ground-truth pixel count per class)."""

    train_features: np.ndarray  # (M, N_FEATURES) float32
    train_labels: np.ndarray  # (M,) majority class, 0 = unknown
    train_image: np.ndarray  # (M,) index into the labelled set
    test_features: np.ndarray  # (K, N_FEATURES) float32
    test_counts: np.ndarray  # (K, C) pixels of each class in the segment
    test_image: np.ndarray  # (K,)


def image_segments(color, depth_m, labels, intr, n_classes: int, felzenszwalb, params: MappingFeaturesConfig):
    """(features (S, F), class pixel counts (S, C)) of one labelled image's segments."""
    segments = felzenszwalb_segments(color, felzenszwalb_settings(felzenszwalb))
    camera, _, valid = world_points(depth_m, intr, np.eye(4), params.min_depth_m, params.max_depth_m)
    normals = pixel_normals(camera, valid, params.normal_step)
    pose = gravity_aligned_pose(gravity_up(normals[valid][::4]))
    heights = (camera[valid].astype(np.float64) @ pose[:3, :3].T)[:, 2]
    floor = estimate_floor_height(heights, params.floor_percentile)
    ids, features = segment_features(color, depth_m, segments, intr, pose, floor, params, camera_normals=normals)
    return features, segment_class_counts(segments, labels, ids, n_classes)


def labelled_set_features(
    mat_path,
    splits_path,
    classes: ClassSet,
    felzenszwalb,
    params: MappingFeaturesConfig,
    image_stride: int,
    progress: bool = True,
) -> LabelledSetFeatures:
    """Segment every `image_stride`-th training and test image of the labelled set."""
    felzenszwalb = felzenszwalb_settings(felzenszwalb)
    mat = LabeledMat(mat_path)
    train, test = read_splits(splits_path, len(mat.scenes))
    table = mat.class_table(class_ids(mat.names, classes, "warn", mat.path))
    n_classes = len(classes)
    height, width = mat.image_size
    intr = color_intrinsics(width, height)
    parts = {}
    for split, indices in (("train", train[:: max(1, image_stride)]), ("test", test[:: max(1, image_stride)])):
        rows = []
        for i in tqdm(indices, desc=f"NYU {split} images", disable=not progress):
            features, counts = image_segments(
                mat.image(int(i)),
                mat.depth_m(int(i)),
                mat.class_labels(int(i), table),
                intr,
                n_classes,
                felzenszwalb,
                params,
            )
            rows.append((features, counts, np.full(len(features), int(i))))
        features, counts, image = (np.concatenate(column) for column in zip(*rows))
        parts[split] = (features.astype(np.float32), counts.astype(np.int64), image.astype(np.int64))
    return LabelledSetFeatures(
        parts["train"][0],
        parts["train"][1].argmax(axis=1),
        parts["train"][2],
        parts["test"][0],
        parts["test"][1],
        parts["test"][2],
    )


def held_out_confusion(classifier, data: LabelledSetFeatures) -> np.ndarray:
    """(C, C) pixel confusion (rows ground truth, columns prediction) on the test images;
    pixels of unknown ground truth are left out, as in the scenes' confusion."""
    n_classes = data.test_counts.shape[1]
    predicted = classifier.predict_proba(data.test_features).argmax(axis=1) + 1
    onehot = np.zeros((len(predicted), n_classes), dtype=np.int64)
    onehot[np.arange(len(predicted)), predicted] = 1
    confusion = data.test_counts.T @ onehot
    confusion[0] = 0
    return confusion


def write_labelled_set(path: str | Path, data: LabelledSetFeatures) -> None:
    atomic_savez(path, **vars(data))


def read_labelled_set(path: str | Path) -> LabelledSetFeatures:
    with open_artifact(path, "NYU labelled-set feature file", "mapping_nyu_features") as arrays:
        data = LabelledSetFeatures(**{key: arrays[key] for key in LabelledSetFeatures.__dataclass_fields__})
    for name in ("train_features", "test_features"):
        if getattr(data, name).ndim != 2 or getattr(data, name).shape[1] != N_FEATURES:
            raise InputError(
                path,
                f"{name} has shape {getattr(data, name).shape}, expected (*, {N_FEATURES}): "
                "re-run mapping_nyu_features",
            )
    return data

"""Segment features of a whole sequence, for two segmentations: the consistent one (ours) and
an independent per-frame Felzenszwalb segmentation (the baseline, and the classifier's
training and Table 2 test segments, as single images are in NYU's labelled set).

On disk one .npz per sequence: per segmentation `<name>_frame`, `<name>_id`, `<name>_features`,
`<name>_gt` (majority ground-truth class, -1 without dense ground truth), `<name>_key` (majority
keyframe annotation, -1 off keyframes), plus `independent_labels` (N, H, W) and `floor_height`.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Mapping

import numpy as np
from tqdm import tqdm

from labelprop.config.mapping import MappingFeaturesConfig
from labelprop.config.segmentation import FelzenszwalbConfig
from labelprop.config.structured import structured
from labelprop.errors import InputError
from labelprop.io.artifacts import open_artifact
from labelprop.io.atomic import atomic_savez
from labelprop.segmentation.graph_segments import felzenszwalb_segments
from labelprop.segmentation.segment_files import SegmentedSequence
from labelprop.semantics.features import (
    N_FEATURES,
    estimate_floor_height,
    segment_class_counts,
    segment_features,
    segment_majority,
    world_points,
)

SEGMENTATIONS = ("independent", "consistent")


@dataclass
class SegmentTable:
    """One row per (frame, segment) of a segmented sequence."""

    frame: np.ndarray  # (M,) frame index
    segment_id: np.ndarray  # (M,) id in that frame's segment map (sorted within a frame)
    features: np.ndarray  # (M, N_FEATURES) float32
    gt: np.ndarray  # (M,) majority ground-truth class, -1 where the store has no dense gt
    key: np.ndarray  # (M,) majority keyframe annotation, -1 off keyframes

    def rows_of(self, frame: int) -> np.ndarray:
        return np.flatnonzero(self.frame == frame)


@dataclass
class SequenceFeatures:
    tables: dict[str, SegmentTable]
    independent_labels: np.ndarray  # (N, H, W) uint32 per-frame segment ids of the baseline
    floor_height: float


def felzenszwalb_settings(felzenszwalb: FelzenszwalbConfig | Mapping) -> FelzenszwalbConfig:
    """segmentation.felzenszwalb as the schema's dataclass (its composed dict is accepted too);
    built once per sequence, outside the frame loop."""
    return structured(FelzenszwalbConfig, felzenszwalb, "segmentation.felzenszwalb")


def sequence_floor_height(store, poses, params: MappingFeaturesConfig) -> float:
    """World floor height of a sequence from a subsample of every frame's points."""
    heights = []
    for frame_id in store.frame_ids[:: max(1, len(store.frame_ids) // 10)]:
        _, world, valid = world_points(
            store.depth_m(frame_id), store.intrinsics, poses[frame_id], params.min_depth_m, params.max_depth_m
        )
        heights.append(world[..., 2][valid][::16])
    return estimate_floor_height(np.concatenate(heights), params.floor_percentile)


def floor_of(store, poses, params: MappingFeaturesConfig) -> float:
    """mapping.features.floor_height, or the sequence's estimate where it is null."""
    return sequence_floor_height(store, poses, params) if params.floor_height is None else float(params.floor_height)


def _segment_rows(
    store,
    poses: dict,
    index: int,
    frame_id: str,
    segments: np.ndarray,
    floor: float,
    p: MappingFeaturesConfig,
    n_classes: int,
    color=None,
    depth=None,
    gt=None,
    key=None,
) -> tuple[np.ndarray, ...]:
    """(frame index, ids, features, majority gt, majority keyframe annotation) of one frame's segments."""
    ids, feats = segment_features(color, depth, segments, store.intrinsics, poses[frame_id], floor, p)
    gt_major = segment_majority(segments, gt, ids, n_classes)[0] if gt is not None else np.full(len(ids), -1)
    key_major = _annotated_majority(segments, key, ids, n_classes) if key is not None else np.full(len(ids), -1)
    return np.full(len(ids), index), ids, feats, gt_major, key_major


def _frame_inputs(store, frame_id: str, keyframes: set) -> dict:
    return {
        "color": store.color(frame_id),
        "depth": store.depth_m(frame_id),
        "gt": store.gt(frame_id) if store.meta.has_gt else None,
        "key": store.label(frame_id) if frame_id in keyframes else None,
    }


def _as_table(parts: list[tuple[np.ndarray, ...]]) -> SegmentTable:
    frame, ids, feats, gt, key = (np.concatenate(column) for column in zip(*parts))
    return SegmentTable(
        frame.astype(np.int64),
        ids.astype(np.int64),
        feats.astype(np.float32),
        gt.astype(np.int64),
        key.astype(np.int64),
    )


def sequence_features(
    store,
    poses: dict,
    consistent: SegmentedSequence,
    features_params: MappingFeaturesConfig,
    felzenszwalb,
    n_classes: int,
    progress: bool = True,
) -> SequenceFeatures:
    if consistent.frame_ids != store.frame_ids:
        raise InputError(
            store.root, "the consistent segmentation covers other frames than the store: re-run segmentation_consistent"
        )
    p, felzenszwalb = features_params, felzenszwalb_settings(felzenszwalb)
    floor = floor_of(store, poses, p)
    rows = {name: [] for name in SEGMENTATIONS}
    independent = []
    keyframes = set(store.keyframes)
    for index, frame_id in enumerate(tqdm(store.frame_ids, desc=f"features {store.name}", disable=not progress)):
        inputs = _frame_inputs(store, frame_id, keyframes)
        own = (felzenszwalb_segments(inputs["color"], felzenszwalb) + 1).astype(np.uint32)
        independent.append(own)
        for name, segments in (("independent", own), ("consistent", consistent.labels[index])):
            rows[name].append(_segment_rows(store, poses, index, frame_id, segments, floor, p, n_classes, **inputs))
    tables = {name: _as_table(parts) for name, parts in rows.items()}
    return SequenceFeatures(tables, np.stack(independent), floor)


def room_features(
    store,
    poses: dict,
    features_params: MappingFeaturesConfig,
    felzenszwalb,
    n_classes: int,
    frame_stride: int,
    progress: bool = True,
) -> SequenceFeatures:
    """Independent-segment features of every `frame_stride`-th frame of a room that only trains
    the classifier (experiment.classifier_rooms): no consistent segmentation, no map, no segment
    maps kept; its world frame is its poses' (z up, floor at `floor_height` or estimated)."""
    p, felzenszwalb = features_params, felzenszwalb_settings(felzenszwalb)
    floor = floor_of(store, poses, p)
    keyframes = set(store.keyframes)
    parts = []
    for index in tqdm(
        range(0, len(store.frame_ids), max(1, frame_stride)), desc=f"features {store.name}", disable=not progress
    ):
        frame_id = store.frame_ids[index]
        inputs = _frame_inputs(store, frame_id, keyframes)
        own = (felzenszwalb_segments(inputs["color"], felzenszwalb) + 1).astype(np.uint32)
        parts.append(_segment_rows(store, poses, index, frame_id, own, floor, p, n_classes, **inputs))
    independent = _as_table(parts)
    empty = SegmentTable(
        *(np.zeros(0, np.int64) for _ in range(2)),
        np.zeros((0, independent.features.shape[1]), np.float32),
        np.zeros(0, np.int64),
        np.zeros(0, np.int64),
    )
    width, height = store.size
    return SequenceFeatures(
        {"independent": independent, "consistent": empty}, np.zeros((0, height, width), np.uint32), floor
    )


def segmentation_table(
    store,
    poses: dict,
    segmented: SegmentedSequence,
    features_params: MappingFeaturesConfig,
    floor: float,
    n_classes: int,
    progress: bool = True,
) -> SegmentTable:
    """Features of one more segmentation of the sequence (an ablation's), on the floor height the
    sequence's own features used, so its rows compare with theirs."""
    if segmented.frame_ids != store.frame_ids:
        raise InputError(
            store.root,
            f"the {segmented.method} segmentation covers other frames than the store: re-run the segmentation rules",
        )
    keyframes = set(store.keyframes)
    parts = [
        _segment_rows(
            store,
            poses,
            index,
            frame_id,
            segmented.labels[index],
            floor,
            features_params,
            n_classes,
            **_frame_inputs(store, frame_id, keyframes),
        )
        for index, frame_id in enumerate(
            tqdm(store.frame_ids, desc=f"features {store.name} {segmented.method}", disable=not progress)
        )
    ]
    return _as_table(parts)


def _annotated_majority(segments, labels, ids, n_classes) -> np.ndarray:
    """Majority annotated class of each segment, ignoring unlabelled pixels (-1 if none)."""
    counts = segment_class_counts(segments, labels, ids, n_classes)
    counts[:, 0] = 0
    return np.where(counts.sum(axis=1) > 0, counts.argmax(axis=1), -1)


def write_features(path: str | Path, data: SequenceFeatures) -> None:
    arrays = {"independent_labels": data.independent_labels, "floor_height": np.array(data.floor_height)}
    for name, table in data.tables.items():
        arrays.update(
            {
                f"{name}_frame": table.frame,
                f"{name}_id": table.segment_id,
                f"{name}_features": table.features,
                f"{name}_gt": table.gt,
                f"{name}_key": table.key,
            }
        )
    atomic_savez(path, **arrays)


def write_segment_table(path: str | Path, table: SegmentTable) -> None:
    atomic_savez(path, frame=table.frame, id=table.segment_id, features=table.features, gt=table.gt, key=table.key)


def _check_width(path, table: SegmentTable, rule: str, name: str = "") -> None:
    """InputError when a feature file holds another feature layout than this code's N_FEATURES."""
    if table.features.ndim != 2 or table.features.shape[1] != N_FEATURES:
        raise InputError(
            path,
            f"{name + ' ' if name else ''}features have shape {table.features.shape}, expected (*, {N_FEATURES}): "
            f"re-run {rule}",
        )


def read_segment_table(path: str | Path) -> SegmentTable:
    with open_artifact(path, "segment feature file", "mapping_features_segmentation") as data:
        table = SegmentTable(data["frame"], data["id"], data["features"], data["gt"], data["key"])
    _check_width(path, table, "mapping_features_segmentation")
    return table


def read_features(path: str | Path) -> SequenceFeatures:
    with open_artifact(path, "segment feature file", "mapping_features") as data:
        tables = {
            name: SegmentTable(
                data[f"{name}_frame"],
                data[f"{name}_id"],
                data[f"{name}_features"],
                data[f"{name}_gt"],
                data[f"{name}_key"],
            )
            for name in SEGMENTATIONS
        }
        result = SequenceFeatures(tables, data["independent_labels"], float(data["floor_height"]))
    for name, table in result.tables.items():
        _check_width(path, table, "mapping_features", name)
    return result

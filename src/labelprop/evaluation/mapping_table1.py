"""Paper 2, Table 1: space-time segmentation metrics of StreamGBH and the consistent
segmentation per scene, ours beside the paper's, with two controls from the same per-frame
segments, StreamGBH at matched total supervoxels, and temporal-consistency columns."""

from __future__ import annotations

from typing import Iterable, Mapping

import numpy as np
import pandas as pd

from labelprop.config.segmentation import SegmentationConfig
from labelprop.config.structured import structured
from labelprop.errors import InputError
from labelprop.paper_numbers import PAPER2_TABLE1, PAPER2_TABLE1_METRICS
from labelprop.segmentation.consistent import poses_in_order
from labelprop.segmentation.graph_segments import scaled_min_size
from labelprop.segmentation.segment_files import SegmentedSequence
from labelprop.segmentation.supervoxel_metrics import METRICS, evaluate
from labelprop.segmentation.temporal import TEMPORAL_METRICS, correspondences, temporal_scores

# rows in table order: the paper's two methods, then the controls
METHODS = ["streamgbh", "streamgbh_total", "consistent", "consistent_nocarry", "independent"]
COLUMNS = METRICS + TEMPORAL_METRICS + ["segments_per_frame", "segments_total"]

TABLE1_NOTES = """\
Rows: streamgbh = StreamGBH at the hierarchy level whose mean segments per frame is closest to
ours (the paper's comparison); streamgbh_total = StreamGBH at the level whose total number of
supervoxels over the video is closest to ours; consistent = ours; consistent_nocarry = ours
without case 3 (carried segments); independent = the same per-frame Felzenszwalb segments with
fresh ids every frame (no temporal consistency). scene "mean" = mean over the scenes.

Columns: ue_* = undersegmentation error, mean and median over ground-truth segments (lower is
better); accuracy_*, boundary_* (recall), explained_variation: higher is better; 2D per frame,
3D over the video, against object instances as ground-truth segments. mean_segment_frames = mean
number of frames a segment id occurs in (higher is more consistent); switch_fraction = fraction
of pixels back-projecting onto a surface of the previous frame whose segment id changes there
(lower is more consistent); segments_per_frame, segments_total = mean segments in a frame and
distinct ids over the video (supervoxels). The 3D metrics alone reward fragmentation: read them
with segments_total and the temporal columns. paper_*: paper 2's NYU v2 scenes, for its two rows.
"""


def score_sequences(
    store,
    sequences: dict[str, SegmentedSequence] | Iterable[tuple[str, SegmentedSequence]],
    params: SegmentationConfig | Mapping,
    poses: dict[str, np.ndarray],
) -> dict[str, dict[str, float]]:
    """Every Table 1 metric of each segmented sequence against the store's object instances;
    `params` is the segmentation group (or its composed dict), `poses` camera-to-world per frame id. `sequences` may be
    (name, sequence) pairs made one at a time, so only one is in memory."""
    if not store.meta.has_instances:
        raise InputError(
            store.root, "the frame store has no instances/: Table 1 needs ground-truth segments (object instance ids)"
        )
    params = structured(SegmentationConfig, params, "segmentation")
    ordered = poses_in_order(store, poses)
    gt = np.stack([store.instances(f) for f in store.frame_ids])
    color = np.stack([store.color(f) for f in store.frame_ids])
    pairs = correspondences([store.depth_m(f) for f in store.frame_ids], ordered, store.intrinsics, params.matching)
    metrics = params.metrics
    scores = {}
    for method, sequence in sequences.items() if isinstance(sequences, dict) else sequences:
        if sequence.frame_ids != store.frame_ids:
            raise InputError(
                store.root, f"the {sequence.method} segmentation covers other frames than the store: re-run it"
            )
        if sequence.labels.shape != gt.shape:
            raise InputError(
                store.root,
                f"{sequence.method} segment maps are {sequence.labels.shape}, frames are {gt.shape}: re-run it",
            )
        scores[method] = evaluate(
            gt,
            sequence.labels,
            color,
            metrics.boundary_tolerance_px,
            scaled_min_size(metrics.min_gt_size, gt.shape[1:]),
        )
        scores[method].update(temporal_scores(sequence.labels, pairs))
        scores[method]["segments_per_frame"] = sequence.mean_segments_per_frame()
        scores[method]["segments_total"] = sequence.segments_total()
    return scores


def table1(rows: list[dict]) -> pd.DataFrame:
    """rows: {scene, paper_scene, method, **scores} -> one row per scene and method, in METHODS
    order, then one "mean" row per method over the scenes (paper columns: only where the paper
    has the row)."""
    records = []
    for row in rows:
        paper = PAPER2_TABLE1.get((row["paper_scene"], row["method"]))
        record = {"scene": row["scene"], "method": row["method"], **{c: row.get(c, np.nan) for c in COLUMNS}}
        for metric, value in zip(PAPER2_TABLE1_METRICS, paper or (None,) * len(PAPER2_TABLE1_METRICS)):
            record[f"paper_{metric}"] = value
        records.append(record)
    frame = pd.DataFrame.from_records(records)
    scenes = {s: k for k, s in enumerate(dict.fromkeys(frame["scene"]))}
    methods = {m: k for k, m in enumerate(METHODS)}
    frame = frame.sort_values(
        ["scene", "method"], key=lambda c: c.map(methods if c.name == "method" else scenes), kind="stable"
    )
    means = frame.drop(columns="scene").groupby("method", sort=False).mean(numeric_only=True).reset_index()
    means.insert(0, "scene", "mean")
    return pd.concat([frame, means], ignore_index=True)

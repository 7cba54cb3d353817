"""Table 1 as a curve over StreamGBH's hierarchy levels: a single matched level hides that
coarser levels trade undersegmentation for accuracy, so every level is scored and plotted
against its total supervoxels, with ours and the two controls as points on the same axes."""

from __future__ import annotations

from typing import Mapping

import numpy as np
import pandas as pd

from labelprop.config.segmentation import SegmentationConfig
from labelprop.config.structured import structured
from labelprop.evaluation.mapping_table1 import COLUMNS, score_sequences
from labelprop.segmentation.streamgbh import level_sequence, run_streamgbh

CURVE_METRICS = ["ue_3d_median", "accuracy_3d", "boundary_3d", "switch_fraction"]  # the figure's panels
POINTS = ["consistent", "consistent_nocarry", "independent"]  # methods drawn as single points


def level_scores(
    store, params: SegmentationConfig | Mapping, poses: dict[str, np.ndarray], progress: bool = False
) -> list[dict]:
    """Table 1 metrics of every StreamGBH level of one sequence; `params` is the segmentation group."""
    params = structured(SegmentationConfig, params, "segmentation")
    segmenter = run_streamgbh(store, params.streamgbh, progress)
    levels = range(params.streamgbh.levels)
    scores = score_sequences(store, ((f"level{k}", level_sequence(store, segmenter, k)) for k in levels), params, poses)
    return [{"level": k, **scores[f"level{k}"]} for k in levels]


def curve_points(scenes: list[str], levels: list[list[dict]], metrics: list[dict]) -> pd.DataFrame:
    """One row per scene and StreamGBH level (method "streamgbh"), then one per scene for each
    method of POINTS (level empty), from `level_scores` and the segmentation_metrics files."""
    records = []
    for scene, per_level, scores in zip(scenes, levels, metrics):
        records += [
            {"scene": scene, "method": "streamgbh", "level": row["level"], **{c: row[c] for c in COLUMNS}}
            for row in per_level
        ]
        records += [
            {"scene": scene, "method": m, "level": None, **{c: scores[m][c] for c in COLUMNS}}
            for m in POINTS
            if m in scores
        ]
    frame = pd.DataFrame.from_records(records)
    frame["level"] = frame["level"].astype("Int64")
    return frame

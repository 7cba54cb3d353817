"""Paper 2, Table 1: space-time segmentation metrics of StreamGBH and the consistent
segmentation per scene, ours beside the paper's."""

from __future__ import annotations

import numpy as np
import pandas as pd

from labelprop.errors import InputError
from labelprop.paper_numbers import PAPER2_TABLE1, PAPER2_TABLE1_METRICS
from labelprop.segmentation.graph_segments import scaled_min_size
from labelprop.segmentation.metrics import evaluate
from labelprop.segmentation.store import SegmentedSequence


def score_sequence(store, sequence: SegmentedSequence, metrics: dict) -> dict[str, float]:
    """Every Table 1 metric of a segmented sequence against the store's object instances."""
    if not store.meta.has_instances:
        raise InputError(store.root, "the frame store has no instances/: Table 1 needs ground-truth segments (object instance ids)")
    if sequence.frame_ids != store.frame_ids:
        raise InputError(store.root, f"the {sequence.method} segmentation covers other frames than the store: re-run it")
    gt = np.stack([store.instances(f) for f in store.frame_ids])
    color = np.stack([store.color(f) for f in store.frame_ids])
    if sequence.labels.shape != gt.shape:
        raise InputError(store.root, f"{sequence.method} segment maps are {sequence.labels.shape}, frames are {gt.shape}: re-run it")
    scores = evaluate(gt, sequence.labels, color, metrics["boundary_tolerance_px"], scaled_min_size(metrics["min_gt_size"], gt.shape[1:]))
    scores["segments_per_frame"] = sequence.mean_segments_per_frame()
    scores["segments_total"] = int(len(np.unique(sequence.origin[:, 1])))
    return scores


def table1(rows: list[dict]) -> pd.DataFrame:
    """rows: {scene, paper_scene, method, **scores} -> one row per scene and method."""
    records = []
    for row in rows:
        paper = PAPER2_TABLE1.get((row["paper_scene"], row["method"]))
        record = {"scene": row["scene"], "method": row["method"]}
        record.update({m: row[m] for m in PAPER2_TABLE1_METRICS})
        record["segments_per_frame"] = row["segments_per_frame"]
        for metric, value in zip(PAPER2_TABLE1_METRICS, paper or (None,) * len(PAPER2_TABLE1_METRICS)):
            record[f"paper_{metric}"] = value
        records.append(record)
    return pd.DataFrame.from_records(records)

"""Paper 1, Table II: propagation accuracy per sequence and method, both protocols, paper beside ours.

Protocols: `keyframes` (the paper's: propagated labels of the evaluation keyframes against their
annotations) and `dense` (synthetic data: every propagated frame against the dense ground truth).
Any number of methods (projection, optical-flow baseline, sweep variants) become rows.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from labelprop.errors import InputError
from labelprop.io import FrameStore
from labelprop.metrics import confusion_matrix, scores
from labelprop.paper_numbers import PAPER1_TABLE2_MEAN
from labelprop.propagation.keyframes import scored_frames
from labelprop.propagation.outputs import PropagatedLabels


def evaluate_run(store: FrameStore, propagated: PropagatedLabels, split: dict, n_classes: int,
                 frame_every: int = 1) -> dict[str, np.ndarray]:
    """Confusion matrices of one propagation run: {'keyframes': ..., 'dense': ... (if the store has gt)}.

    keyframes: the split's evaluation keyframes against their annotations (the paper's protocol);
    dense: the frames `scored_frames` names for `frame_every` (the same for every method, so
    methods that label more frames are not scored on more) against the dense ground truth.
    """
    result = {"keyframes": np.zeros((n_classes, n_classes), dtype=np.int64)}
    for frame_id in split["evaluate"]:
        result["keyframes"] += confusion_matrix(store.label(frame_id), propagated.labels(frame_id), n_classes)
    if store.meta.has_gt:
        dense = np.zeros((n_classes, n_classes), dtype=np.int64)
        scored = scored_frames(store.frame_ids, split["propagate"], split["evaluate"], frame_every)
        labelled = set(propagated.frames)
        missing = [f for f in scored if f not in labelled]
        if missing:
            raise InputError(propagated.root, f"frame {missing[0]} (one of {len(missing)} scored frames) has no propagated "
                             f"label: the run labelled fewer frames than propagation.frame_every={frame_every} asks; rerun it")
        for frame_id in scored:
            dense += confusion_matrix(store.gt(frame_id), propagated.labels(frame_id), n_classes)
        result["dense"] = dense
    return result


def _metric_row(confusion: np.ndarray, class_names) -> dict:
    values = scores(confusion)
    row = {"global": 100 * values["global"], "average_per_class": 100 * values["average_per_class"], "mean_iou": 100 * values["mean_iou"]}
    for c, name in enumerate(class_names[1:], start=1):
        row[f"acc_{name}"] = 100 * values["per_class_accuracy"][c]
    for c, name in enumerate(class_names[1:], start=1):
        row[f"iou_{name}"] = 100 * values["per_class_iou"][c]
    row["pixels"] = values["pixels"]
    return row


def propagation_table(records: list[dict], class_names) -> pd.DataFrame:
    """records: dicts with sequence, method, variant, protocol, confusion. One row each, then a
    `mean` row per (protocol, method, variant) averaging the sequences, with the paper's mean."""
    rows = []
    for record in records:
        rows.append({"protocol": record["protocol"], "method": record["method"], "variant": record["variant"], "sequence": record["sequence"], **_metric_row(record["confusion"], class_names)})
    table = pd.DataFrame(rows)
    metric_columns = [c for c in table.columns if c not in ("protocol", "method", "variant", "sequence", "pixels")]
    out = []
    for (protocol, method, variant), group in table.groupby(["protocol", "method", "variant"], sort=False):
        out.append(group)
        mean = {"protocol": protocol, "method": method, "variant": variant, "sequence": "mean"}
        mean.update(group[metric_columns].mean(skipna=True).to_dict())
        mean["pixels"] = group["pixels"].sum()
        out.append(pd.DataFrame([mean]))
    table = pd.concat(out, ignore_index=True)
    for metric in ("global", "average_per_class", "mean_iou"):
        paper = [PAPER1_TABLE2_MEAN.get(m, {}).get(metric) if s == "mean" else None for m, s in zip(table["method"], table["sequence"])]
        table.insert(table.columns.get_loc(metric) + 1, f"paper_{metric}", pd.array(paper, dtype="Float64"))
    table["pixels"] = table["pixels"].astype("Int64")
    return table

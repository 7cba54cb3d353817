"""Is leaving the pixels without keyframe evidence unlabelled worth it? (labelprop.propagation.evidence_mask)

On the frames Table II scores, a method's labelled ground-truth pixels split into those with
evidence (kept: a user gets their label) and those without (left unlabelled: the filled label
a user would otherwise get). Per method and sequence: coverage (the kept share), the accuracy of
the kept pixels, the accuracy the filled ones have, and their error-rate ratio
(1 - filled accuracy) / (1 - kept accuracy): how many times as often a filled pixel is wrong.
Worth it where that ratio is well above 1.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from labelprop.evaluation.table2 import protocol_frames

COUNTS = ("labelled", "kept", "kept_right", "filled_right")
COLUMNS = ("coverage (%)", "kept accuracy (%)", "filled accuracy (%)", "error ratio")


def coverage_counts(truth: np.ndarray, labels: np.ndarray, evidence: np.ndarray) -> dict:
    """Counts of one frame: labelled ground-truth pixels, those with evidence, and the right
    ones among the kept and among the filled (labels: the stored, filled labels)."""
    labelled = truth > 0
    right = labelled & (labels == truth)
    kept = labelled & evidence
    return {
        "labelled": int(labelled.sum()),
        "kept": int(kept.sum()),
        "kept_right": int((right & evidence).sum()),
        "filled_right": int((right & ~evidence).sum()),
    }


def coverage_rows(stores: dict, splits: dict, runs: dict, methods, score_every: int, protocol="dense") -> list:
    """`coverage_counts` of every frame `protocol` scores (labelprop.evaluation.table2.protocol_frames)
    for each of `methods` with a run in `runs` ((method, sequence) -> PropagatedLabels) that
    records an evidence mask, summed per method and sequence; method by method, then sequence by
    sequence. Under `dense`, stores without dense ground truth give no rows. A frame's truth is
    read once for all methods."""
    methods = list(methods)
    rows_of = [[] for _ in methods]  # per method (in the order given), its rows
    for sequence, store in stores.items():
        if protocol == "dense" and not store.meta.has_gt:
            continue
        frames, truth_of = protocol_frames(store, splits[sequence], protocol, score_every)
        measured = {i: runs[(method, sequence)] for i, method in enumerate(methods) if (method, sequence) in runs}
        if not frames or not measured:
            continue
        sums = {i: dict.fromkeys(COUNTS, 0) for i in measured}
        for frame_id in frames:
            truth = truth_of(frame_id)
            for i, run in list(measured.items()):
                evidence = run.evidence(frame_id)
                if evidence is None:  # a method without a mask (floors, oracle): nothing to measure
                    del measured[i]
                    continue
                counts = coverage_counts(truth, run.labels(frame_id), evidence)
                sums[i] = {key: sums[i][key] + counts[key] for key in COUNTS}
        for i in measured:
            rows_of[i].append({"method": methods[i], "sequence": sequence, **sums[i]})
    return [row for rows in rows_of for row in rows]


def _scores(labelled, kept, kept_right, filled_right) -> dict:
    filled = labelled - kept
    kept_acc = kept_right / kept if kept else float("nan")
    filled_acc = filled_right / filled if filled else float("nan")
    return {
        "coverage (%)": 100.0 * kept / labelled if labelled else float("nan"),
        "kept accuracy (%)": 100.0 * kept_acc,
        "filled accuracy (%)": 100.0 * filled_acc,
        "error ratio": error_ratio(kept_acc, filled_acc),
    }


def error_ratio(kept_accuracy: float, filled_accuracy: float) -> float:
    """(1 - filled) / (1 - kept): inf where the kept pixels are all right and a filled one wrong."""
    kept_error, filled_error = 1.0 - kept_accuracy, 1.0 - filled_accuracy
    if np.isnan(kept_error) or np.isnan(filled_error):
        return float("nan")
    if kept_error == 0.0:
        return float("inf") if filled_error > 0 else float("nan")
    return filled_error / kept_error


def _mean(values: list[float]) -> float:
    """Mean of the defined values (nan where none is)."""
    defined = [v for v in values if not np.isnan(v)]
    return float(np.mean(defined)) if defined else float("nan")


def coverage_table(rows: list[dict]) -> pd.DataFrame:
    """A row per method and sequence from `coverage_rows`, then per method a `mean` row: coverage
    over its sequences; both accuracies over the sequences that have kept and filled pixels (so they
    compare the same sequences), and the ratio of those mean accuracies."""
    columns = ["method", "sequence", *COLUMNS]
    out = []
    for method in dict.fromkeys(row["method"] for row in rows):
        scored = [
            {"method": method, "sequence": row["sequence"], **_scores(*(row[key] for key in COUNTS))}
            for row in rows
            if row["method"] == method
        ]
        both = [row for row in scored if not np.isnan(row["error ratio"])]  # something kept and filled
        mean = {"coverage (%)": _mean([row["coverage (%)"] for row in scored])}
        mean.update({column: _mean([row[column] for row in both]) for column in COLUMNS[1:3]})
        mean["error ratio"] = error_ratio(mean["kept accuracy (%)"] / 100.0, mean["filled accuracy (%)"] / 100.0)
        out += [*scored, {"method": method, "sequence": "mean", **mean}]
    return pd.DataFrame(out, columns=columns)

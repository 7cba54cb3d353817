"""Paper 1, Table II: propagation accuracy per sequence and method, both protocols, paper beside ours.

Protocols: `keyframes` (the paper's: propagated labels of the evaluation keyframes against their
annotations) and `dense` (synthetic data: every propagated frame against the dense ground truth;
a store without dense ground truth has no dense rows, and `dense_protocol_note` says so).
Any number of methods (projection, optical-flow baseline, sweep variants) become rows.
"""

from __future__ import annotations

from typing import Callable

import numpy as np
import pandas as pd

from labelprop.bootstrap import (
    block_weights,
    bootstrap_p,
    frame_intervals,
    frame_resampled_scores,
    percentile_interval,
)
from labelprop.errors import InputError
from labelprop.evaluation.family import family_columns, gain_text
from labelprop.evaluation.paired import MIN_UNITS_WITHOUT_SPREAD, TEST_NAME, claim_verdict, mean_interval, paired_t
from labelprop.io import FrameStore
from labelprop.io.propagated import PropagatedLabels
from labelprop.metrics import batch_scores, confusion_matrix, scores
from labelprop.paper_numbers import PAPER1_TABLE2_MEAN
from labelprop.propagation.keyframes import scored_frames
from labelprop.propagation.table2_runs import OURS


def protocol_frames(store: FrameStore, split: dict, protocol: str, score_every: int = 1) -> tuple[list, Callable]:
    """(frames, truth_of) a protocol scores: `keyframes`, the split's evaluation frames against
    their annotations (store.label); `dense`, the frames `scored_frames` names for `score_every`
    against the dense ground truth (store.gt)."""
    if protocol == "dense":
        return scored_frames(store.frame_ids, split["propagate"], split["evaluate"], score_every), store.gt
    return list(split["evaluate"]), store.label


def evaluate_frames(
    store: FrameStore, propagated: PropagatedLabels, split: dict, n_classes: int, score_every: int = 1
) -> dict[str, dict]:
    """Per-frame confusion matrices of one propagation run, per protocol:
    {'keyframes': {'frames': [...], 'confusions': (n, C, C)}, 'dense': ... (if the store has gt)}.

    keyframes: the split's evaluation frames against their annotations (the paper's protocol);
    dense: the frames `scored_frames` names for `score_every` (the same for every method, so
    methods that label more frames are not scored on more) against the dense ground truth.
    """
    evaluate, label_of = protocol_frames(store, split, "keyframes")
    result = {
        "keyframes": _stack(
            evaluate, lambda f: confusion_matrix(label_of(f), propagated.labels(f), n_classes), n_classes
        )
    }
    if store.meta.has_gt:
        scored, gt_of = protocol_frames(store, split, "dense", score_every)
        labelled = set(propagated.frames)
        missing = [f for f in scored if f not in labelled]
        if missing:
            raise InputError(
                propagated.root,
                f"frame {missing[0]} (one of {len(missing)} scored frames) has no propagated "
                f"label: the run labelled fewer frames than the every {score_every}-th frame "
                "the table scores; rerun it",
            )
        result["dense"] = _stack(
            scored, lambda f: confusion_matrix(gt_of(f), propagated.labels(f), n_classes), n_classes
        )
    return result


def dense_protocol_note(stores: dict[str, FrameStore]) -> str:
    """Why Table II lacks dense rows, for its notes: the sequences without dense ground truth
    (real data annotated on keyframes only); "" when every store has it."""
    without = [name for name, store in stores.items() if not store.meta.has_gt]
    if not without:
        return ""
    if len(without) == len(stores):
        which, rows = "no sequence has", "every row is"
    else:
        which, rows = f"{', '.join(without)} {'has' if len(without) == 1 else 'have'} no", "their rows are"
    return (
        f"No dense protocol: {which} dense ground truth (the data annotates keyframes only), so {rows} "
        "scored on the keyframes protocol alone; there superpixel_oracle takes each superpixel's majority "
        "class from the annotation, so it labels, and is scored on, the annotated evaluation frames."
    )


def _stack(frames: list[str], confusion_of, n_classes: int) -> dict:
    confusions = (
        np.stack([confusion_of(f) for f in frames]) if frames else np.zeros((0, n_classes, n_classes), np.int64)
    )
    return {"frames": list(frames), "confusions": confusions}


def evaluate_run(
    store: FrameStore, propagated: PropagatedLabels, split: dict, n_classes: int, score_every: int = 1
) -> dict[str, np.ndarray]:
    """Summed confusion matrix per protocol of `evaluate_frames` (what a table row scores)."""
    return {
        protocol: scored["confusions"].sum(axis=0)
        for protocol, scored in evaluate_frames(store, propagated, split, n_classes, score_every).items()
    }


def run_energy(propagated: PropagatedLabels, frames: list[str]) -> float:
    """Mean per-pixel CRF energy (eq. 1) the run recorded for `frames`; NaN when it records none."""
    values = [propagated.manifest["frames"][f].get("energy") for f in frames if f in propagated.manifest["frames"]]
    values = [v for v in values if v is not None]
    return float(np.mean(values)) if values else float("nan")


def _metric_row(confusion: np.ndarray, class_names) -> dict:
    values = scores(confusion)
    row = {
        "global": 100 * values["global"],
        "average_per_class": 100 * values["average_per_class"],
        "mean_iou": 100 * values["mean_iou"],
    }
    for c, name in enumerate(class_names[1:], start=1):
        row[f"acc_{name}"] = 100 * values["per_class_accuracy"][c]
    for c, name in enumerate(class_names[1:], start=1):
        row[f"iou_{name}"] = 100 * values["per_class_iou"][c]
    row["pixels"] = values["pixels"]
    return row


# What each row is, for a reader of the table: floors and the oracle bound the methods.
METHOD_ROLES = {
    "copy_previous_keyframe": "floor",
    "copy_nearest_keyframe": "floor",
    "projection_votes": "ablation: no superpixels, no CRF",
    "optical_flow": "baseline (paper 1)",
    "projection_paper": "paper 1 as written",
    "projection": "ablation: ours without the refinement",
    OURS: "ours",
    "projection_every_keyframe": "ours reading every keyframe, not only the two nearest",
    "superpixel_oracle": "ORACLE (ceiling; reads the ground truth)",
}
SUMMARY_METRICS = ("global", "average_per_class", "mean_iou")
# Paper 1's Table II mean row names its own method `projection`: that is our projection_paper.
PAPER_ROWS = {"projection_paper": "projection", "optical_flow": "optical_flow"}


def protocol_block(protocol: str, block: int) -> int:
    """Frames per bootstrap block of a protocol: `block` (propagation.interval_block) for the
    dense protocol's consecutive frames; 1 for the keyframes protocol, whose evaluation frames
    are annotated keyframes far apart and are resampled whole."""
    return int(block) if protocol == "dense" else 1


def paper_mean(method: str, metric: str):
    """Paper 1's Table II mean of the row our `method` reproduces, or None."""
    return PAPER1_TABLE2_MEAN.get(PAPER_ROWS.get(method, ""), {}).get(metric)


def propagation_table(records: list[dict], class_names, block: int = 1) -> pd.DataFrame:
    """records: dicts with sequence, method, variant, protocol and either confusion (C, C) or
    confusions (n_frames, C, C) (then each row gets a 95 % block-bootstrap interval over its
    frames, `protocol_block` frames a block), optionally energy. One row each, then a `mean` row
    per (protocol, method, variant) averaging the sequences, with the paper's mean and the 95 %
    t interval over the sequences (with one sequence: that sequence's own interval)."""
    rows = []
    for record in records:
        confusions = record.get("confusions")
        confusion = record["confusion"] if confusions is None else np.asarray(confusions).sum(axis=0)
        row = {
            "protocol": record["protocol"],
            "method": record["method"],
            "variant": record["variant"],
            "sequence": record["sequence"],
            **_metric_row(confusion, class_names),
        }
        intervals = (
            frame_intervals(confusions, protocol_block(record["protocol"], block)) if confusions is not None else {}
        )
        for metric in SUMMARY_METRICS:
            row[f"{metric}_ci_low"], row[f"{metric}_ci_high"] = intervals.get(metric, (np.nan, np.nan))
        row["frames"] = len(confusions) if confusions is not None else np.nan
        row["energy"] = record.get("energy", np.nan)
        rows.append(row)
    table = pd.DataFrame(rows)
    interval_columns = [f"{m}_ci_{side}" for m in SUMMARY_METRICS for side in ("low", "high")]
    metric_columns = [
        c
        for c in table.columns
        if c not in ("protocol", "method", "variant", "sequence", "pixels", "frames", *interval_columns)
    ]
    out = []
    for (protocol, method, variant), group in table.groupby(["protocol", "method", "variant"], sort=False):
        out.append(group)
        mean = {"protocol": protocol, "method": method, "variant": variant, "sequence": "mean"}
        mean.update(group[metric_columns].mean(skipna=True).to_dict())
        for metric in SUMMARY_METRICS:
            mean[f"{metric}_ci_low"], mean[f"{metric}_ci_high"] = _mean_row_interval(group, metric)
        mean["pixels"] = group["pixels"].sum()
        mean["frames"] = group["frames"].sum(min_count=1)
        out.append(pd.DataFrame([mean]))
    table = pd.concat(out, ignore_index=True)
    table.insert(table.columns.get_loc("method") + 1, "role", [METHOD_ROLES.get(m, "") for m in table["method"]])
    for metric in SUMMARY_METRICS:
        paper = [paper_mean(m, metric) if s == "mean" else None for m, s in zip(table["method"], table["sequence"])]
        table[f"paper_{metric}"] = pd.array(paper, dtype="Float64")
    # the three summary metrics first, then their intervals, then the paper's values, then the rest
    leading = [
        "protocol",
        "method",
        "role",
        "variant",
        "sequence",
        *SUMMARY_METRICS,
        *interval_columns,
        *[f"paper_{m}" for m in SUMMARY_METRICS],
        "frames",
        "energy",
    ]
    table = table[leading + [c for c in table.columns if c not in leading]]
    table["pixels"] = table["pixels"].astype("Int64")
    table["frames"] = table["frames"].astype("Int64")
    if table["energy"].isna().all():
        table = table.drop(columns="energy")
    return table


def _mean_row_interval(group: pd.DataFrame, metric: str) -> tuple[float, float]:
    """The mean row's 95 % interval: the t interval over the sequences, or with one sequence its
    own (frame) interval."""
    if len(group) == 1:
        row = group.iloc[0]
        return float(row[f"{metric}_ci_low"]), float(row[f"{metric}_ci_high"])
    values = group[metric].to_numpy(dtype=np.float64)
    _, low, high = mean_interval(values[np.isfinite(values)])
    return low, high


# Table II's claims, each tested on every protocol and on FAMILY_METRICS: (a, b) means a - b.
# Paper 1's claim is its method as written against its baseline; ours is tested against each.
DIFFERENCES = (
    ("projection_paper", "optical_flow"),
    (OURS, "projection_paper"),
    (OURS, "optical_flow"),
    (OURS, "projection"),
    (OURS, "projection_votes"),
    ("projection_every_keyframe", OURS),
    (OURS, "superpixel_oracle"),
)
FAMILY_METRICS = ("global", "mean_iou")
PRIMARY_METRIC = "mean_iou"  # the claim's headline verdict: IoU cannot be gained by labelling frequent classes alone
DIFFERENCE_COLUMNS = [
    "protocol",
    "difference",
    "sequence",
    "metric",
    "value",
    "ci_low",
    "ci_high",
    "test",
    "units",
    "sd",
    "standard_error",
    "p_value",
    "verdict",
    "paper_gain",
]
BOOTSTRAP_TEST = "block bootstrap over frames (two-sided)"


def paper_gain(a: str, b: str, metric: str) -> float:
    """Paper 1's own gain a - b in its Table II mean row, NaN where it reports no such pair."""
    pa, pb = paper_mean(a, metric), paper_mean(b, metric)
    return float("nan") if pa is None or pb is None else float(pa - pb)


def _bootstrap_test(value: float, samples: np.ndarray | None, frames: int) -> dict:
    """A one-sequence difference tested by its paired bootstrap samples: interval, standard error
    and p. Samples without spread on fewer than MIN_UNITS_WITHOUT_SPREAD frames decide nothing."""
    if samples is None:
        nan = float("nan")
        return {"ci_low": nan, "ci_high": nan, "standard_error": nan, "p_value": nan, "units": frames}
    low, high = percentile_interval(samples)
    spread = float(np.std(samples, ddof=1))
    p = bootstrap_p(samples)
    if spread <= 1e-9 * max(1.0, abs(value)):  # no spread beyond the rounding of the resampled sums
        spread = 0.0
    if spread == 0.0 and frames < MIN_UNITS_WITHOUT_SPREAD and value != 0.0:
        p = float("nan")
    return {"ci_low": low, "ci_high": high, "standard_error": spread, "p_value": p, "units": frames}


def paired_differences(records: list[dict], pairs=DIFFERENCES, block: int = 1) -> pd.DataFrame:
    """a - b per protocol, sequence and metric. A sequence's row: the paired block bootstrap over
    the frames both scored (the same resamples for both, `protocol_block` frames a block), its
    interval, standard error and p. The mean row: the paired t-test over the sequences (its
    interval, sd and p); with one sequence, that sequence's bootstrap. Then the family's columns
    (`labelprop.evaluation.family`) on the mean rows of FAMILY_METRICS, and paper 1's own gain."""
    by = {(r["protocol"], r["method"], r["sequence"]): r for r in records if r.get("confusions") is not None}
    rows = []
    protocols = list(dict.fromkeys(r["protocol"] for r in records))
    sequences = list(dict.fromkeys(r["sequence"] for r in records))
    for protocol in protocols:
        for a, b in pairs:
            per_sequence = {m: [] for m in SUMMARY_METRICS}
            for sequence in sequences:
                ra, rb = by.get((protocol, a, sequence)), by.get((protocol, b, sequence))
                if ra is None or rb is None:
                    continue
                ca, cb = np.asarray(ra["confusions"]), np.asarray(rb["confusions"])
                point_a = batch_scores(ca.sum(axis=0)[None])
                point_b = batch_scores(cb.sum(axis=0)[None])
                samples = None
                if len(ca) >= 2 and len(ca) == len(cb):
                    weights = block_weights(len(ca), protocol_block(protocol, block))
                    sa, sb = frame_resampled_scores(ca, weights), frame_resampled_scores(cb, weights)
                    samples = {m: sa[m] - sb[m] for m in SUMMARY_METRICS}
                for metric in SUMMARY_METRICS:
                    difference = 100.0 * float(point_a[metric][0] - point_b[metric][0])
                    test = _bootstrap_test(difference, samples[metric] if samples else None, len(ca))
                    row = {
                        "protocol": protocol,
                        "difference": f"{a} - {b}",
                        "sequence": sequence,
                        "metric": metric,
                        "value": difference,
                        "test": BOOTSTRAP_TEST,
                        "sd": float("nan"),
                        **test,
                        "verdict": claim_verdict(difference, test["p_value"]),
                        "paper_gain": float("nan"),
                    }
                    per_sequence[metric].append(row)
                    rows.append(row)
            for metric in SUMMARY_METRICS:
                if per_sequence[metric]:
                    rows.append({**_mean_row(per_sequence[metric]), "paper_gain": paper_gain(a, b, metric)})
    differences = pd.DataFrame(rows, columns=DIFFERENCE_COLUMNS)
    members = (differences["sequence"] == "mean") & differences["metric"].isin(FAMILY_METRICS)
    differences["primary"] = members & (differences["metric"] == PRIMARY_METRIC)
    return family_columns(differences, gain="value", units="units", members=members.to_numpy())


def _mean_row(per_sequence: list[dict]) -> dict:
    """The mean row of one difference and metric from its sequences' rows."""
    first = per_sequence[0]
    if len(per_sequence) == 1:
        return {**first, "sequence": "mean"}
    values = np.array([r["value"] for r in per_sequence])
    test = paired_t(values, np.zeros_like(values))
    return {
        "protocol": first["protocol"],
        "difference": first["difference"],
        "sequence": "mean",
        "metric": first["metric"],
        "value": float(values.mean()),
        "ci_low": test["ci_low"],
        "ci_high": test["ci_high"],
        "test": f"{TEST_NAME} over sequences",
        "units": test["n"],
        "sd": test["sd"],
        "standard_error": float("nan"),
        "p_value": test["p_value"],
        "verdict": claim_verdict(float(values.mean()), test["p_value"]),
    }


def difference_notes(differences: pd.DataFrame) -> str:
    """One line per difference of the mean rows: per family metric the value, paired interval, p
    before and after Holm's correction, the detectable gain, and the reading after the correction."""
    means = differences[(differences["sequence"] == "mean") & differences["metric"].isin(FAMILY_METRICS)]
    lines = []
    for (protocol, difference), group in means.groupby(["protocol", "difference"], sort=False):
        parts = [f"{gain_text(row, 'value', row['metric'])}: {row['reading']}" for _, row in group.iterrows()]
        lines.append(f"- {protocol}: {difference}: " + "; ".join(parts))
    return "\n".join(lines)

"""The two semantic maps of a sequence (paper 2, section 4 and 5.3).

Baseline: independent per-frame segments classified by the SVM, every fused pixel votes for
its segment's most probable class, a voxel takes the majority. Ours: consistent segments with
transferred scores (equation 2), unary = geometric-mean unary of the fused pixels (equation 4),
dense CRF over the voxels (equations 5-7). Ground truth of a voxel: the majority ground-truth
class of the pixels fused into it (0 = unknown, excluded from the accuracy).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from labelprop.errors import InputError
from labelprop.mapping.dense_crf import dense_crf
from labelprop.mapping.fusion import FusedPixels, fuse_frames
from labelprop.mapping.vote import geometric_mean_unary, majority_vote, safe_log
from labelprop.segmentation.store import SegmentedSequence
from labelprop.semantics.classifier import SegmentClassifier
from labelprop.semantics.sequence import SequenceFeatures, SegmentTable
from labelprop.semantics.transfer import transfer_sequence


@dataclass
class SemanticMaps:
    fused: FusedPixels
    truth: np.ndarray  # (V,) majority ground-truth class id, 0 = unknown
    baseline: np.ndarray  # (V,) class ids by majority vote
    ours: np.ndarray  # (V,) class ids by the dense CRF
    crf_seconds: float

    def accuracy(self, labels: np.ndarray) -> float:
        known = self.truth > 0
        return float(np.mean(labels[known] == self.truth[known])) if known.any() else float("nan")


def table_scores(classifier: SegmentClassifier, table: SegmentTable) -> list[tuple[np.ndarray, np.ndarray]]:
    """Per frame (sorted segment ids, SVM probabilities (S, L))."""
    probs = classifier.predict_proba(table.features)
    n_frames = int(table.frame.max()) + 1 if len(table.frame) else 0
    return [(table.segment_id[rows], probs[rows]) for rows in (table.rows_of(k) for k in range(n_frames))]


def pixel_rows(segments: np.ndarray, ids: np.ndarray, flat: np.ndarray, where: str) -> np.ndarray:
    """Row in `ids` of the segment of each chosen pixel."""
    values = segments.reshape(-1)[flat]
    rows = np.searchsorted(ids, values)
    if np.any(rows >= len(ids)) or np.any(ids[np.minimum(rows, len(ids) - 1)] != values):
        raise InputError(None, f"{where}: the segment features do not cover every segment of the segment map (re-run mapping_features)")
    return rows


def frame_predictions(segments: np.ndarray, ids: np.ndarray, probs: np.ndarray) -> np.ndarray:
    """Dense class-id map of a frame (each pixel takes its segment's most probable class)."""
    rows = pixel_rows(segments, ids, np.arange(segments.size), "prediction")
    return (probs.argmax(axis=1)[rows] + 1).reshape(segments.shape)


def confusion(gt: np.ndarray, predicted: np.ndarray, n_classes: int) -> np.ndarray:
    """(C, C) pixel counts, rows = ground truth, columns = prediction, unknown (0) gt left out."""
    known = gt.reshape(-1) > 0
    pairs = gt.reshape(-1)[known].astype(np.int64) * n_classes + predicted.reshape(-1)[known]
    return np.bincount(pairs, minlength=n_classes * n_classes).reshape(n_classes, n_classes)


def build_maps(store, poses: dict, features: SequenceFeatures, consistent: SegmentedSequence, classifier: SegmentClassifier,
               params: dict, test_frames: list[int], progress: bool = True) -> tuple[SemanticMaps, np.ndarray]:
    """Both maps of a sequence and the classifier's Table 2 confusion on its test frames."""
    n_labels, n_classes = classifier.n_labels, classifier.n_labels + 1
    if consistent.frame_ids != store.frame_ids or len(features.independent_labels) != len(store.frame_ids):
        raise InputError(store.root, "segments or features cover other frames than the store: re-run the segmentation and mapping_features rules")
    independent = table_scores(classifier, features.tables["independent"])
    svm_consistent = table_scores(classifier, features.tables["consistent"])
    transferred = transfer_sequence(svm_consistent, [consistent.inherited(k).astype(np.int64) for k in range(len(store.frame_ids))], params["transfer"]["c"])

    frames = [(store.color(f), store.depth_m(f), poses[f]) for f in store.frame_ids]
    fused = fuse_frames(frames, store.intrinsics, params["voxel_size"], params["pixel_stride"], params["features"]["min_depth_m"], params["features"]["max_depth_m"])
    eps = params["crf"]["probability_floor"]
    votes = np.zeros((fused.n_voxels, n_labels), np.int64)
    log_sum = np.zeros((fused.n_voxels, n_labels))
    truth_votes = np.zeros((fused.n_voxels, n_classes), np.int64)
    table2 = np.zeros((n_classes, n_classes), np.int64)
    for k, frame_id in enumerate(store.frame_ids):
        flat, voxel = fused.pixels_of(k)
        ids, probs = independent[k]
        rows = pixel_rows(features.independent_labels[k], ids, flat, f"frame {frame_id}")
        votes += np.bincount(voxel * n_labels + probs.argmax(axis=1)[rows], minlength=fused.n_voxels * n_labels).reshape(-1, n_labels)
        ids_c, probs_c = svm_consistent[k][0], transferred[k]
        rows_c = pixel_rows(consistent.labels[k], ids_c, flat, f"frame {frame_id}")
        log_p = safe_log(probs_c, eps)[rows_c]
        for label in range(n_labels):
            log_sum[:, label] += np.bincount(voxel, weights=log_p[:, label], minlength=fused.n_voxels)
        if store.meta.has_gt:
            gt = store.gt(frame_id)
            truth_votes += np.bincount(voxel * n_classes + gt.reshape(-1)[flat], minlength=fused.n_voxels * n_classes).reshape(-1, n_classes)
            if k in test_frames:
                table2 += confusion(gt, frame_predictions(features.independent_labels[k], ids, probs), n_classes)
    baseline = majority_vote(votes) + 1
    unary = geometric_mean_unary(log_sum, fused.count)
    start = time.perf_counter()
    ours, _ = dense_crf(unary, fused.centroid, fused.color, params["crf"])
    crf_seconds = time.perf_counter() - start
    truth = majority_vote(truth_votes) if store.meta.has_gt else np.zeros(fused.n_voxels, np.int64)
    return SemanticMaps(fused, truth, baseline, ours + 1, crf_seconds), table2

"""The semantic maps of a sequence (paper 2, section 4 and 5.3): the baseline, ours and an
ORACLE ceiling.

Baseline: independent per-frame segments classified by the SVM, every fused pixel votes for
its segment's most probable class, a voxel takes the majority. Ours: consistent segments with
transferred scores (equation 2), unary = geometric-mean unary of the fused pixels (equation 4),
dense CRF over the voxels (equations 5-7). ORACLE: the consistent segments, each given its true
majority class, fused by majority vote (the ablation's oracle cell). Ground truth of a voxel: the majority ground-truth
class of the pixels fused into it (0 = unknown, excluded from the accuracy).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from labelprop.config.mapping import MappingConfig, MappingFeaturesConfig
from labelprop.errors import InputError
from labelprop.mapping.evidence import pixel_rows, variant_evidence
from labelprop.mapping.fusion import FusedPixels, fuse_frames
from labelprop.mapping.labelling import label_voxels, voxel_accuracy
from labelprop.mapping.vote import majority_vote
from labelprop.segmentation.segment_files import SegmentedSequence
from labelprop.semantics.classifier import SegmentClassifier
from labelprop.semantics.sequence import SegmentTable, SequenceFeatures
from labelprop.semantics.transfer import transfer_sequence


@dataclass
class SemanticMaps:
    fused: FusedPixels
    truth: np.ndarray  # (V,) majority ground-truth class id, 0 = unknown
    baseline: np.ndarray  # (V,) class ids by majority vote
    ours: np.ndarray  # (V,) class ids by the dense CRF
    crf_seconds: float
    oracle: np.ndarray  # (V,) class ids by majority vote of consistent segments given their true class (ORACLE)

    def accuracy(self, labels: np.ndarray) -> float:
        return voxel_accuracy(self.truth, labels)


def table_scores(classifier: SegmentClassifier, table: SegmentTable) -> list[tuple[np.ndarray, np.ndarray]]:
    """Per frame (sorted segment ids, SVM probabilities (S, L))."""
    probs = classifier.predict_proba(table.features)
    n_frames = int(table.frame.max()) + 1 if len(table.frame) else 0
    return [(table.segment_id[rows], probs[rows]) for rows in (table.rows_of(k) for k in range(n_frames))]


def oracle_scores(table: SegmentTable, n_labels: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """Per frame (ids, one-hot probabilities of each segment's majority ground-truth class);
    segments without known ground truth get a uniform distribution (they then carry no vote
    the truth could score)."""
    probs = np.full((len(table.gt), n_labels), 1.0 / n_labels)
    known = table.gt > 0
    probs[known] = 0.0
    probs[np.flatnonzero(known), table.gt[known] - 1] = 1.0
    n_frames = int(table.frame.max()) + 1 if len(table.frame) else 0
    return [(table.segment_id[rows], probs[rows]) for rows in (table.rows_of(k) for k in range(n_frames))]


def frame_predictions(segments: np.ndarray, ids: np.ndarray, probs: np.ndarray) -> np.ndarray:
    """Dense class-id map of a frame (each pixel takes its segment's most probable class)."""
    rows = pixel_rows(segments, ids, np.arange(segments.size), "prediction")
    return (probs.argmax(axis=1)[rows] + 1).reshape(segments.shape)


def confusion(gt: np.ndarray, predicted: np.ndarray, n_classes: int) -> np.ndarray:
    """(C, C) pixel counts, rows = ground truth, columns = prediction, unknown (0) gt left out."""
    known = gt.reshape(-1) > 0
    pairs = gt.reshape(-1)[known].astype(np.int64) * n_classes + predicted.reshape(-1)[known]
    return np.bincount(pairs, minlength=n_classes * n_classes).reshape(n_classes, n_classes)


def voxel_truth_votes(fused: FusedPixels, index: int, gt: np.ndarray, n_classes: int) -> np.ndarray:
    """(V, C) ground-truth class counts of the pixels frame `index` fused into each voxel."""
    flat, voxel = fused.pixels_of(index)
    return np.bincount(voxel * n_classes + gt.reshape(-1)[flat], minlength=fused.n_voxels * n_classes).reshape(
        -1, n_classes
    )


def fuse_scene(
    store, poses: dict, voxel_size: float, pixel_stride: int, features: MappingFeaturesConfig
) -> FusedPixels:
    """Every frame of a scene fused into the map's voxels (mapping.voxel_size, mapping.pixel_stride
    and the depth range of mapping.features); the frames are read one at a time, never all held at once."""
    return fuse_frames(
        ((store.color(f), store.depth_m(f), poses[f]) for f in store.frame_ids),
        store.intrinsics,
        voxel_size,
        pixel_stride,
        features,
    )


def build_maps(
    store,
    poses: dict,
    features: SequenceFeatures,
    consistent: SegmentedSequence,
    classifier: SegmentClassifier,
    mapping: MappingConfig,
    test_frames: list[int],
    progress: bool = True,
) -> tuple[SemanticMaps, np.ndarray]:
    """The three maps of a sequence and the classifier's Table 2 confusion on its test frames."""
    n_labels, n_classes = classifier.n_labels, classifier.n_labels + 1
    if consistent.frame_ids != store.frame_ids or len(features.independent_labels) != len(store.frame_ids):
        raise InputError(
            store.root,
            "segments or features cover other frames than the store: "
            "re-run the segmentation and mapping_features rules",
        )
    independent = table_scores(classifier, features.tables["independent"])
    svm_consistent = table_scores(classifier, features.tables["consistent"])
    transferred = transfer_sequence(
        svm_consistent,
        [consistent.inherited(k).astype(np.int64) for k in range(len(store.frame_ids))],
        mapping.transfer.c,
    )

    fused = fuse_scene(store, poses, mapping.voxel_size, mapping.pixel_stride, mapping.features)
    truth_votes = np.zeros((fused.n_voxels, n_classes), np.int64)
    table2 = np.zeros((n_classes, n_classes), np.int64)
    if store.meta.has_gt:
        for k, frame_id in enumerate(store.frame_ids):
            gt = store.gt(frame_id)
            truth_votes += voxel_truth_votes(fused, k, gt, n_classes)
            if k in test_frames:
                ids, probs = independent[k]
                table2 += confusion(gt, frame_predictions(features.independent_labels[k], ids, probs), n_classes)
    truth = majority_vote(truth_votes) if store.meta.has_gt else np.zeros(fused.n_voxels, np.int64)

    def evidence(labels, frame_scores):
        return variant_evidence(
            fused, truth, labels, frame_scores, n_labels, mapping.crf.probability_floor, store.frame_ids
        )

    ours_scores = [(ids, probs) for (ids, _), probs in zip(svm_consistent, transferred)]
    oracle = oracle_scores(features.tables["consistent"], n_labels)
    baseline, _ = label_voxels(evidence(features.independent_labels, independent), "vote", None)
    ours, crf_seconds = label_voxels(evidence(consistent.labels, ours_scores), "crf_geometric", mapping.crf)
    ceiling, _ = label_voxels(evidence(consistent.labels, oracle), "vote", None)
    return SemanticMaps(fused, truth, baseline, ours, crf_seconds, ceiling), table2

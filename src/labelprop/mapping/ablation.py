"""Paper 2's Table 3 taken apart: which segments, which per-segment scores, which fusion.

Table 3 compares two recipes that differ in three switches at once (the segments, semantic
transfer, the dense CRF). The ablation crosses them, each cell a cached variant
(labelprop.mapping.cells names them):

  segments  independent (per-frame Felzenszwalb, the baseline's), consistent (ours),
            consistent_nocarry (ours without carried segments, case 3 off)
  scores    svm (the classifier's), transferred (equation 2 along the segment ids; segments
            whose ids never come from the previous frame have nothing to transfer, so
            independent segments have no such cell), oracle (each segment's true majority
            class: the ceiling a segmentation allows, marked as such)
  fusion    vote (majority of the pixels' most probable classes) or the dense CRF over the
            geometric mean (equation 4), the arithmetic mean or the vote fractions
Oracle scores are fused by vote only: they are one-hot, so every unary agrees with the vote.
"""

from __future__ import annotations

import numpy as np

from labelprop.config.mapping import MappingFeaturesConfig, MappingTransferConfig
from labelprop.mapping.cells import SCORES
from labelprop.mapping.fusion import FusedPixels
from labelprop.mapping.semantic_map import fuse_scene, oracle_scores, table_scores, voxel_truth_votes
from labelprop.mapping.vote import majority_vote
from labelprop.semantics.sequence import SegmentTable
from labelprop.semantics.transfer import transfer_sequence


def segment_scores(
    scores: str,
    table: SegmentTable,
    classifier,
    inherited: list[np.ndarray] | None,
    transfer: MappingTransferConfig | None,
    n_labels: int,
) -> list[tuple[np.ndarray, np.ndarray]]:
    """Per frame (sorted segment ids, (S, L) class probabilities) under one choice of scores
    (the oracle needs no classifier; only transferred scores read `transfer`, None otherwise)."""
    if scores == "oracle":
        return oracle_scores(table, n_labels)
    svm = table_scores(classifier, table)
    if scores == "svm":
        return svm
    if scores == "transferred":
        if inherited is None:
            raise ValueError("transferred scores need a segmentation whose ids carry over between frames")
        if transfer is None:
            raise ValueError("transferred scores need the mapping.transfer settings")
        return list(zip([ids for ids, _ in svm], transfer_sequence(svm, inherited, transfer.c)))
    raise ValueError(f"unknown scores {scores!r}: expected one of {SCORES}")


def fuse_with_truth(
    store, poses: dict, voxel_size: float, pixel_stride: int, features: MappingFeaturesConfig, n_classes: int
) -> tuple[FusedPixels, np.ndarray]:
    """The scene's fusion (as mapping_map does) and each voxel's truth: what every evidence file of
    the scene shares, so the frames are read once per scene, not once per evidence file."""
    fused = fuse_scene(store, poses, voxel_size, pixel_stride, features)
    if not store.meta.has_gt:
        return fused, np.zeros(fused.n_voxels, np.int64)
    truth_votes = np.zeros((fused.n_voxels, n_classes), np.int64)
    for k, frame_id in enumerate(store.frame_ids):
        truth_votes += voxel_truth_votes(fused, k, store.gt(frame_id), n_classes)
    return fused, majority_vote(truth_votes)

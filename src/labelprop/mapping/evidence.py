"""What the fused pixels say about each voxel, kept apart from how a label is then chosen.

A map's labels come from per-pixel class probabilities (a segment's SVM scores, transferred or
not, painted onto its pixels) and one fusion rule (majority vote, or a dense CRF over some
unary). The evidence holds every per-voxel sum those rules read, so each fusion of the same
segments and scores (paper 2's Table 3 and its ablation) is a cheap step on one cached file:

    votes     (V, L) pixels whose most probable class is l
    log_sum   (V, L) sum of log max(p, floor) over the fused pixels (equation 4's numerator)
    prob_sum  (V, L) sum of p
    count     (V,)   fused pixels
    truth     (V,)   majority ground-truth class, 0 = unknown
    centroid, color  the voxels' mean position and RGB (the dense CRF's features)
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from labelprop.errors import InputError
from labelprop.io.artifacts import open_artifact
from labelprop.io.atomic import atomic_savez
from labelprop.mapping.fusion import FusedPixels
from labelprop.mapping.vote import safe_log

EVIDENCE_ARRAYS = ("votes", "log_sum", "prob_sum", "count", "truth", "centroid", "color")


@dataclass
class VoxelEvidence:
    votes: np.ndarray
    log_sum: np.ndarray
    prob_sum: np.ndarray
    count: np.ndarray
    truth: np.ndarray
    centroid: np.ndarray
    color: np.ndarray

    @property
    def n_labels(self) -> int:
        return self.votes.shape[1]


def pixel_rows(segments: np.ndarray, ids: np.ndarray, flat: np.ndarray, where: str) -> np.ndarray:
    """Row in `ids` of the segment of each chosen pixel."""
    values = segments.reshape(-1)[flat]
    rows = np.searchsorted(ids, values)
    if np.any(rows >= len(ids)) or np.any(ids[np.minimum(rows, len(ids) - 1)] != values):
        raise InputError(
            None,
            f"{where}: the segment features do not cover every segment of the segment map (re-run mapping_features)",
        )
    return rows


class EvidenceAccumulator:
    """Sums one segmentation's per-pixel class probabilities into the voxels, frame by frame."""

    def __init__(self, fused: FusedPixels, n_labels: int, probability_floor: float):
        self.fused, self.n_labels, self.floor = fused, n_labels, probability_floor
        v = fused.n_voxels
        self.votes = np.zeros((v, n_labels), np.int64)
        self.log_sum = np.zeros((v, n_labels))
        self.prob_sum = np.zeros((v, n_labels))

    def add_frame(self, index: int, segments: np.ndarray, ids: np.ndarray, probs: np.ndarray, where: str) -> None:
        """Frame `index` of the fusion, its segment map, sorted segment ids and their (S, L) probabilities."""
        flat, voxel = self.fused.pixels_of(index)
        rows = pixel_rows(segments, ids, flat, where)
        n_voxels, n_labels = self.fused.n_voxels, self.n_labels
        self.votes += np.bincount(voxel * n_labels + probs.argmax(axis=1)[rows], minlength=n_voxels * n_labels).reshape(
            -1, n_labels
        )
        log_p, p = safe_log(probs, self.floor)[rows], probs[rows]
        for label in range(n_labels):
            self.log_sum[:, label] += np.bincount(voxel, weights=log_p[:, label], minlength=n_voxels)
            self.prob_sum[:, label] += np.bincount(voxel, weights=p[:, label], minlength=n_voxels)

    def evidence(self, truth: np.ndarray) -> VoxelEvidence:
        f = self.fused
        return VoxelEvidence(self.votes, self.log_sum, self.prob_sum, f.count, truth, f.centroid, f.color)


def variant_evidence(
    fused: FusedPixels,
    truth: np.ndarray,
    labels: np.ndarray,
    frame_scores: list[tuple[np.ndarray, np.ndarray]],
    n_labels: int,
    probability_floor: float,
    frame_ids: list[str] | None = None,
) -> VoxelEvidence:
    """One segmentation's scores summed into the voxels of the scene's fusion (the map's and the
    ablation's evidence alike).

    labels (N, H, W) segment ids of every frame; frame_scores per frame (ids, probabilities);
    frame_ids name the frames in errors (their index where not given)."""
    accumulator = EvidenceAccumulator(fused, n_labels, probability_floor)
    for k, (ids, probs) in enumerate(frame_scores):
        accumulator.add_frame(k, labels[k], ids, probs, f"frame {frame_ids[k] if frame_ids else k}")
    return accumulator.evidence(truth)


FUSED_ARRAYS = ("frame", "flat", "voxel", "keys", "centroid", "color", "count")


def write_fused(path: str | Path, fused: FusedPixels, truth: np.ndarray) -> None:
    """A scene's fusion and its voxels' truth, shared by the scene's evidence files."""
    atomic_savez(
        path,
        voxel_size=np.array(fused.voxel_size),
        truth=truth,
        **{name: getattr(fused, name) for name in FUSED_ARRAYS},
    )


def read_fused(path: str | Path) -> tuple[FusedPixels, np.ndarray]:
    with open_artifact(path, "fused voxel file", "mapping_fused") as data:
        missing = {"voxel_size", "truth", *FUSED_ARRAYS} - set(data.files)
        if missing:
            raise InputError(
                path, f"not a fused voxel file: arrays {sorted(missing)} are missing (re-run mapping_fused)"
            )
        fused = FusedPixels(float(data["voxel_size"]), *(data[name] for name in FUSED_ARRAYS))
        truth = data["truth"]
    if len(truth) != fused.n_voxels or len(fused.voxel) != len(fused.frame):
        raise InputError(
            path,
            f"arrays of mismatched shapes: {fused.n_voxels} voxels, {len(truth)} truths, "
            f"{len(fused.voxel)} fused pixels",
        )
    return fused, truth


def write_evidence(path: str | Path, evidence: VoxelEvidence) -> None:
    atomic_savez(path, **{name: getattr(evidence, name) for name in EVIDENCE_ARRAYS})


def read_evidence(path: str | Path) -> VoxelEvidence:
    with open_artifact(path, "voxel evidence file", "mapping_evidence") as data:
        missing = set(EVIDENCE_ARRAYS) - set(data.files)
        if missing:
            raise InputError(
                path, f"not a voxel evidence file: arrays {sorted(missing)} are missing (re-run mapping_evidence)"
            )
        evidence = VoxelEvidence(**{name: data[name] for name in EVIDENCE_ARRAYS})
    if evidence.votes.shape != evidence.log_sum.shape or len(evidence.count) != len(evidence.votes):
        raise InputError(
            path,
            f"arrays of mismatched shapes: votes {evidence.votes.shape}, log_sum {evidence.log_sum.shape}, "
            f"count {evidence.count.shape}",
        )
    return evidence

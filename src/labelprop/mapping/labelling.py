"""Voxel labels from voxel evidence: majority vote (paper 2's baseline) or the dense CRF over one
of three unaries. Equation 4's geometric mean is the paper's; the arithmetic mean and the vote
fractions are the ablation's alternatives (a single confident wrong pixel drags a geometric mean
down much further than an arithmetic one)."""

from __future__ import annotations

import time

import numpy as np

from labelprop.config.mapping import MappingCrfConfig
from labelprop.crf.dense_crf import compile_kernels, dense_crf
from labelprop.mapping.cells import FUSIONS, UNARIES
from labelprop.mapping.evidence import VoxelEvidence
from labelprop.mapping.vote import geometric_mean_unary, majority_vote, safe_log


def unary_energy(evidence: VoxelEvidence, unary: str, probability_floor: float) -> np.ndarray:
    """(V, L) -log of the voxel's class probability under one averaging of its pixels."""
    n = np.maximum(evidence.count, 1)[:, None]
    if unary == "geometric":
        return geometric_mean_unary(evidence.log_sum, evidence.count)
    if unary == "arithmetic":
        return -safe_log(evidence.prob_sum / n, probability_floor)
    if unary == "votes":
        return -safe_log(evidence.votes / n, probability_floor)
    raise ValueError(f"unknown unary {unary!r}: expected one of {UNARIES}")


def label_voxels(evidence: VoxelEvidence, fusion: str, crf: MappingCrfConfig | None) -> tuple[np.ndarray, float]:
    """(class ids (V,) = label + 1, seconds the dense CRF took, numba's start-up in this process
    left out; 0 for the vote, which reads no `crf` settings and takes None)."""
    if fusion == "vote":
        return majority_vote(evidence.votes) + 1, 0.0
    if not fusion.startswith("crf_"):
        raise ValueError(f"unknown fusion {fusion!r}: expected one of {FUSIONS}")
    if crf is None:
        raise ValueError(f"fusion {fusion!r} needs the mapping.crf settings")
    unary = unary_energy(evidence, fusion[len("crf_") :], crf.probability_floor)
    compile_kernels()
    start = time.perf_counter()
    labels, _ = dense_crf(unary, evidence.centroid, evidence.color, crf)
    return labels + 1, time.perf_counter() - start


def voxel_accuracy(truth: np.ndarray, labels: np.ndarray) -> float:
    """Fraction of voxels with known ground truth (truth > 0) that got it."""
    known = truth > 0
    return float(np.mean(labels[known] == truth[known])) if known.any() else float("nan")

"""Labels of map voxels from their fused pixels: majority vote (paper 2's baseline) and the
geometric-mean unary of the dense CRF (equation 4)."""

from __future__ import annotations

import numpy as np


def majority_vote(votes: np.ndarray) -> np.ndarray:
    """(V, L) vote counts -> (V,) most voted label; ties go to the lowest label."""
    return votes.argmax(axis=1)


def geometric_mean_unary(log_prob_sum: np.ndarray, count: np.ndarray) -> np.ndarray:
    """Equation 4: psi_u(y_i) = -log((prod over the N fused pixels of p(y_i | p)) ^ (1/N))
    = -(sum of log p) / N, from the per-voxel sums of log-probabilities (V, L) and counts (V,)."""
    return -(log_prob_sum / np.maximum(count, 1)[:, None])


def safe_log(prob: np.ndarray, eps: float) -> np.ndarray:
    """log of probabilities clipped at eps (a zero SVM probability would make the unary infinite)."""
    return np.log(np.maximum(prob, eps))

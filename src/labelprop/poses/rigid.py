"""Rigid motion from 3D-3D correspondences: Kabsch (SVD) and RANSAC over it, refined on inliers.

Every function returns M with dst ~= M[:3, :3] @ src + M[:3, 3], i.e. the transform taking
points of the source camera frame into the destination camera frame.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def kabsch_batch(src: np.ndarray, dst: np.ndarray) -> np.ndarray:
    """Least-squares rotations and translations for K point sets at once: (K, n, 3) -> (K, 4, 4)."""
    mu_s = src.mean(axis=1, keepdims=True)
    mu_d = dst.mean(axis=1, keepdims=True)
    cov = np.matmul((src - mu_s).transpose(0, 2, 1), dst - mu_d)
    u, _, vt = np.linalg.svd(cov)
    d = np.sign(np.linalg.det(np.matmul(u, vt)))  # no reflections
    d[d == 0] = 1.0
    v = vt.transpose(0, 2, 1).copy()
    v[:, :, 2] *= d[:, None]
    rotation = np.matmul(v, u.transpose(0, 2, 1))  # V diag(1,1,d) U^T
    transform = np.tile(np.eye(4), (len(src), 1, 1))
    transform[:, :3, :3] = rotation
    transform[:, :3, 3] = mu_d[:, 0] - np.matmul(rotation, mu_s.transpose(0, 2, 1))[:, :, 0]
    return transform


def kabsch(src: np.ndarray, dst: np.ndarray) -> np.ndarray:
    """The SVD solution (Arun / Kabsch) for one set of at least 3 non-collinear correspondences."""
    src = np.asarray(src, dtype=float)
    dst = np.asarray(dst, dtype=float)
    if src.shape != dst.shape or src.ndim != 2 or src.shape[1] != 3 or len(src) < 3:
        raise ValueError(f"kabsch needs two (n >= 3, 3) arrays of equal shape, got {src.shape} and {dst.shape}")
    return kabsch_batch(src[None], dst[None])[0]


def nearest_rigid(pose: np.ndarray) -> np.ndarray:
    """Project a 4x4 onto the nearest rigid transform (rotation via SVD).

    Chained products, text files and solvers round rotations off; left alone, the error grows
    through the constant-velocity recursion, and evo rejects the poses.
    """
    pose = np.array(pose, dtype=float)
    u, _, vt = np.linalg.svd(pose[:3, :3])
    pose[:3, :3] = u @ np.diag([1.0, 1.0, np.linalg.det(u @ vt)]) @ vt
    pose[3] = (0.0, 0.0, 0.0, 1.0)
    return pose


def residuals(transform: np.ndarray, src: np.ndarray, dst: np.ndarray) -> np.ndarray:
    return np.linalg.norm(src @ transform[:3, :3].T + transform[:3, 3] - dst, axis=1)


@dataclass
class RigidFit:
    transform: np.ndarray  # 4x4, src frame -> dst frame
    inliers: np.ndarray  # bool mask over the correspondences
    n_inliers: int
    rmse: float  # of the inliers, metres


def ransac_rigid(
    src: np.ndarray,
    dst: np.ndarray,
    threshold: float,
    iterations: int = 300,
    refine_rounds: int = 3,
    rng: np.random.Generator | None = None,
) -> RigidFit | None:
    """RANSAC over minimal 3-point Kabsch hypotheses, all scored at once; None if under 3 matches.

    The best hypothesis (most inliers) is re-fitted by Kabsch on its inliers, and inliers are
    re-selected with the re-fitted motion, `refine_rounds` times.
    """
    src = np.asarray(src, dtype=float)
    dst = np.asarray(dst, dtype=float)
    n = len(src)
    if n < 3:
        return None
    rng = rng or np.random.default_rng(0)
    # three distinct indices per hypothesis
    picks = (
        np.stack([rng.choice(n, 3, replace=False) for _ in range(iterations)])
        if n < 12
        else _distinct_triples(rng, n, iterations)
    )
    hypotheses = kabsch_batch(src[picks], dst[picks])
    # squared residuals of every correspondence under every hypothesis, (K, n)
    moved = np.matmul(hypotheses[:, :3, :3], src.T) + hypotheses[:, :3, 3:]
    moved -= dst.T[None]
    sq = np.einsum("kcn,kcn->kn", moved, moved, optimize=False)
    counts = (sq < threshold**2).sum(axis=1)
    best = int(np.argmax(counts))
    transform = hypotheses[best]
    inliers = sq[best] < threshold**2
    for _ in range(refine_rounds):
        if inliers.sum() < 3:
            break
        transform = kabsch(src[inliers], dst[inliers])
        updated = residuals(transform, src, dst) < threshold
        if np.array_equal(updated, inliers):
            break
        inliers = updated
    res = residuals(transform, src, dst)
    n_in = int(inliers.sum())
    rmse = float(np.sqrt(np.mean(res[inliers] ** 2))) if n_in else float("inf")
    return RigidFit(transform, inliers, n_in, rmse)


def _distinct_triples(rng: np.random.Generator, n: int, k: int) -> np.ndarray:
    """k random index triples without repeats inside a triple (rejection on the rare collisions)."""
    picks = rng.integers(0, n, size=(k, 3))
    bad = (picks[:, 0] == picks[:, 1]) | (picks[:, 0] == picks[:, 2]) | (picks[:, 1] == picks[:, 2])
    while bad.any():
        picks[bad] = rng.integers(0, n, size=(int(bad.sum()), 3))
        bad = (picks[:, 0] == picks[:, 1]) | (picks[:, 0] == picks[:, 2]) | (picks[:, 1] == picks[:, 2])
    return picks

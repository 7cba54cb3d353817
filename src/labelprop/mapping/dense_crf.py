"""Fully connected CRF over the map's voxels (paper 2, equations 3, 5-7), mean-field inference
with pydensecrf2's arbitrary-feature API (Kraehenbuehl & Koltun's permutohedral filtering).

Pairwise = Potts compatibility times
    w1 exp(-|p_i - p_j|^2 / 2 theta_alpha^2 - |I_i - I_j|^2 / 2 theta_beta^2)   appearance
  + w2 exp(-|p_i - p_j|^2 / 2 theta_gamma^2)                                    smoothness
with p the voxel's 3D position (metres) and I its RGB colour (0..255).

The voxels are handed to pydensecrf in Morton (Z-curve) order of their position: the lattice
numbers its vertices in the order points arrive, so nearby points then share nearby memory
and splatting, blurring and slicing run from cache (1.6x faster on a million voxels in random
order). The model is unchanged; only the float32 summation order of the filtering differs.
"""

from __future__ import annotations

import numpy as np
import pydensecrf.densecrf as dcrf

from labelprop.config.mapping import MappingCrfConfig

MORTON_BITS = 21
"""Bits per axis of the Morton code: 3 * 21 fit one uint64."""


def crf_features(positions: np.ndarray, colors: np.ndarray, crf: MappingCrfConfig) -> tuple[np.ndarray, np.ndarray]:
    """(appearance (6, V), smoothness (3, V)) float32 feature rows scaled by the kernel widths,
    so the Gaussian in feature space has unit width."""
    pos = np.asarray(positions, dtype=np.float64)
    pos = pos - pos.mean(axis=0) if len(pos) else pos  # float32 keeps precision near the origin
    appearance = np.concatenate(
        [pos / crf.appearance_theta_m, np.asarray(colors, np.float64) / crf.appearance_theta_color], axis=1
    )
    smoothness = pos / crf.smoothness_theta_m
    return np.ascontiguousarray(appearance.T, dtype=np.float32), np.ascontiguousarray(smoothness.T, dtype=np.float32)


def _spread_bits(values: np.ndarray) -> np.ndarray:
    """uint64 with bit b of `values` (< 2^21) moved to bit 3b."""
    x = values.astype(np.uint64) & np.uint64(0x1FFFFF)
    for shift, mask in (
        (32, 0x1F00000000FFFF),
        (16, 0x1F0000FF0000FF),
        (8, 0x100F00F00F00F00F),
        (4, 0x10C30C30C30C30C3),
        (2, 0x1249249249249249),
    ):
        x = (x | (x << np.uint64(shift))) & np.uint64(mask)
    return x


def morton_order(positions: np.ndarray, cell: float) -> np.ndarray:
    """Permutation visiting the points along a Z-curve over cubes of edge `cell`."""
    cells = np.floor((positions - positions.min(axis=0)) / cell).astype(np.int64)
    cells = np.minimum(cells, (1 << MORTON_BITS) - 1)
    code = (
        _spread_bits(cells[:, 0])
        | (_spread_bits(cells[:, 1]) << np.uint64(1))
        | (_spread_bits(cells[:, 2]) << np.uint64(2))
    )
    return np.argsort(code, kind="stable")


def mean_field(unary: np.ndarray, positions: np.ndarray, colors: np.ndarray, crf: MappingCrfConfig) -> np.ndarray:
    """(V, L) float32 mean-field marginals Q of pydensecrf's DenseCRF, points in the given order."""
    n, n_labels = unary.shape
    model = dcrf.DenseCRF(n, n_labels)
    model.setUnaryEnergy(np.ascontiguousarray(unary.T, dtype=np.float32))
    appearance, smoothness = crf_features(positions, colors, crf)
    if crf.appearance_weight > 0:
        model.addPairwiseEnergy(appearance, compat=float(crf.appearance_weight))
    if crf.smoothness_weight > 0:
        model.addPairwiseEnergy(smoothness, compat=float(crf.smoothness_weight))
    return np.asarray(model.inference(int(crf.iterations)), dtype=np.float32).reshape(n_labels, n).T


def dense_crf(
    unary: np.ndarray, positions: np.ndarray, colors: np.ndarray, crf: MappingCrfConfig
) -> tuple[np.ndarray, np.ndarray]:
    """unary (V, L) energies (e.g. equation 4), positions (V, 3), colors (V, 3) ->
    (labels (V,) in 0..L-1 = argmax of Q, Q (V, L) mean-field marginals), in the input order."""
    n, n_labels = unary.shape
    if n == 0:
        return np.zeros(0, np.int64), np.zeros((0, n_labels), np.float32)
    positions = np.asarray(positions, dtype=np.float64)
    order = morton_order(positions, float(crf.smoothness_theta_m))
    q = np.empty((n, n_labels), np.float32)
    q[order] = mean_field(np.asarray(unary)[order], positions[order], np.asarray(colors)[order], crf)
    return q.argmax(axis=1), q

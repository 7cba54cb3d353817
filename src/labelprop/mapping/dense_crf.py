"""Fully connected CRF over the map's voxels (paper 2, equations 3, 5-7), Kraehenbuehl & Koltun's
mean-field inference with permutohedral filtering: the model and arithmetic of pydensecrf's
DenseCRF (Potts compatibility, symmetric normalisation), the filtering from
`labelprop.mapping.permutohedral`, which builds its lattice by sorting and runs on every core.
pydensecrf itself stays the reference the tests and the benchmark compare against, and the
fallback for a map too large for packed lattice keys.

Pairwise = Potts compatibility times
    w1 exp(-|p_i - p_j|^2 / 2 theta_alpha^2 - |I_i - I_j|^2 / 2 theta_beta^2)   appearance
  + w2 exp(-|p_i - p_j|^2 / 2 theta_gamma^2)                                    smoothness
with p the voxel's 3D position (metres) and I its RGB colour (0..255).

The voxels are filtered in Morton (Z-curve) order of their position: nearby points then share
nearby memory, and splatting and slicing run from cache. The model is unchanged; only the
float32 summation order of the filtering differs.
"""

from __future__ import annotations

import numpy as np
import pydensecrf.densecrf as dcrf
from numba import njit, prange

from labelprop.config.mapping import MappingCrfConfig
from labelprop.mapping.permutohedral import FilterBuffers, build_lattice, gaussian_filter, radix_argsort

MORTON_BITS = 21
"""Bits per axis of the Morton code: 3 * 21 fit one uint64."""


def crf_features(positions: np.ndarray, colors: np.ndarray, crf: MappingCrfConfig) -> tuple[np.ndarray, np.ndarray]:
    """(appearance (V, 6), smoothness (V, 3)) float32 features divided by the kernel widths, so
    the Gaussian in feature space has unit width."""
    pos = np.asarray(positions, dtype=np.float64)
    pos = pos - pos.mean(axis=0) if len(pos) else pos  # float32 keeps precision near the origin
    appearance = np.empty((len(pos), 6), np.float32)
    appearance[:, :3] = pos / crf.appearance_theta_m
    appearance[:, 3:] = np.asarray(colors, np.float64) / crf.appearance_theta_color
    return appearance, (pos / crf.smoothness_theta_m).astype(np.float32)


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
    return radix_argsort(code.astype(np.int64))


def kernels(positions: np.ndarray, colors: np.ndarray, crf: MappingCrfConfig) -> list[tuple[np.ndarray, float]]:
    """The pairwise kernels in pydensecrf's order, ((V, d) scaled features, Potts weight), those
    of weight 0 left out."""
    appearance, smoothness = crf_features(positions, colors, crf)
    pairs = [(appearance, float(crf.appearance_weight)), (smoothness, float(crf.smoothness_weight))]
    return [(features, weight) for features, weight in pairs if weight > 0]


def pydensecrf_mean_field(
    unary: np.ndarray, positions: np.ndarray, colors: np.ndarray, crf: MappingCrfConfig
) -> np.ndarray:
    """(V, L) float32 mean-field marginals Q of pydensecrf's DenseCRF, points in the given order."""
    n, n_labels = unary.shape
    model = dcrf.DenseCRF(n, n_labels)
    model.setUnaryEnergy(np.ascontiguousarray(unary.T, dtype=np.float32))
    for features, weight in kernels(positions, colors, crf):
        model.addPairwiseEnergy(np.ascontiguousarray(features.T), compat=weight)
    return np.asarray(model.inference(int(crf.iterations)), dtype=np.float32).reshape(n_labels, n).T


@njit(parallel=True, cache=True, nogil=True)
def _softmax(q, energy):
    """q = exp(energy) normalised per point, the maximum subtracted first (DenseCRF's
    expAndNormalize)."""
    n, width = energy.shape
    for p in prange(n):
        top = energy[p, 0]
        for c in range(1, width):
            top = max(top, energy[p, c])
        total = np.float32(0)
        for c in range(width):
            q[p, c] = np.exp(energy[p, c] - top)
            total += q[p, c]
        for c in range(width):
            q[p, c] = q[p, c] / total


def mean_field(unary: np.ndarray, positions: np.ndarray, colors: np.ndarray, crf: MappingCrfConfig) -> np.ndarray:
    """(V, L) float32 mean-field marginals Q, points in the given order: DenseCRF.inference with
    each kernel normalised symmetrically by 1 / sqrt(K 1)."""
    n, n_labels = unary.shape
    pairs = kernels(positions, colors, crf)
    lattices = [build_lattice(features) for features, _ in pairs]
    if any(lattice is None for lattice in lattices):
        return pydensecrf_mean_field(unary, positions, colors, crf)
    buffers = FilterBuffers(lattices, n_labels)
    unary = np.ascontiguousarray(unary, dtype=np.float32)
    ones = np.ones((n, 1), np.float32)
    norms = []
    for lattice in lattices:
        total = gaussian_filter(lattice, ones, np.empty((n, 1), np.float32), buffers)[:, 0]
        norms.append((1.0 / np.sqrt(total.astype(np.float64) + 1e-20)).astype(np.float32))
    unary_negated = np.negative(unary)
    q, energy = np.empty_like(unary), unary_negated.copy()  # without kernels the energy is -unary
    _softmax(q, unary_negated)
    for _ in range(int(crf.iterations)):
        for k, (lattice, norm, (_, weight)) in enumerate(zip(lattices, norms, pairs)):
            # energy = -unary - (Potts message -w * norm * K(norm * q)), one kernel after the other
            start = unary_negated if k == 0 else energy
            gaussian_filter(lattice, q, energy, buffers, scale=norm, factor=-weight, base=start)
        _softmax(q, energy)
    return q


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
    q_sorted = mean_field(_gather_float32(np.asarray(unary), order), positions[order], np.asarray(colors)[order], crf)
    q = _scatter(q_sorted, order)
    return q.argmax(axis=1), q


@njit(parallel=True, cache=True, nogil=True)
def _gather_float32(values, order):
    """values[order] as float32, in one pass."""
    out = np.empty((order.shape[0], values.shape[1]), np.float32)
    for i in prange(order.shape[0]):
        for c in range(values.shape[1]):
            out[i, c] = values[order[i], c]
    return out


@njit(parallel=True, cache=True, nogil=True)
def _scatter(values, order):
    """out with out[order] = values."""
    out = np.empty_like(values)
    for i in prange(order.shape[0]):
        out[order[i]] = values[i]
    return out

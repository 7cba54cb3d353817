"""Fully connected CRF over the map's voxels (paper 2, equations 3, 5-7), Kraehenbuehl & Koltun's
mean-field inference with permutohedral filtering: the model and arithmetic of pydensecrf's
DenseCRF (Potts compatibility, symmetric normalisation), the filtering from
`labelprop.crf.permutohedral`, which runs on every core. pydensecrf itself stays the
reference the tests and the benchmark compare against, and the fallback for a map too large for
packed lattice keys.

Pairwise = Potts compatibility times
    w1 exp(-|p_i - p_j|^2 / 2 theta_alpha^2 - |I_i - I_j|^2 / 2 theta_beta^2)   appearance
  + w2 exp(-|p_i - p_j|^2 / 2 theta_gamma^2)                                    smoothness
with p the voxel's 3D position (metres) and I its RGB colour (0..255).

The voxels are filtered in Morton (Z-curve) order of their position: nearby points then share
nearby memory, the lattice's per-chunk table catches the vertices they share, and splatting and
slicing run from cache. The model is unchanged; only the float32 summation order of the
filtering differs.
"""

from __future__ import annotations

import functools

import numpy as np
import pydensecrf.densecrf as dcrf
from numba import njit, prange

from labelprop.config.mapping import MappingCrfConfig
from labelprop.crf.permutohedral import (
    CHUNK,
    FilterBuffers,
    build_lattice,
    corner_sum,
    gaussian_filter,
    radix_argsort,
    slice_alpha,
    splat_and_blur,
)
from labelprop.memory import without_huge_page_advice

MORTON_BITS = 21
"""Bits per axis of the Morton code: 3 * 21 fit one uint64."""


def crf_features(positions: np.ndarray, colors: np.ndarray, crf: MappingCrfConfig) -> tuple[np.ndarray, np.ndarray]:
    """(appearance (V, 6), smoothness (V, 3)) float32 features divided by the kernel widths, so
    the Gaussian in feature space has unit width."""
    return sorted_features(positions, colors, np.arange(len(positions)), crf)


def sorted_features(
    positions: np.ndarray, colors: np.ndarray, order: np.ndarray, crf: MappingCrfConfig
) -> tuple[np.ndarray, np.ndarray]:
    """crf_features of positions[order], colors[order], gathered and scaled in one pass.
    Positions are centred first: float32 keeps its precision near the origin."""
    positions = np.asarray(positions, dtype=np.float64)
    centre = positions.mean(axis=0) if len(positions) else np.zeros(3)
    widths = np.array([crf.appearance_theta_m, crf.appearance_theta_color, crf.smoothness_theta_m], np.float64)
    return _scaled_features(positions, np.asarray(colors, np.float64), np.asarray(order, np.int64), centre, widths)


@njit(parallel=True, cache=True, nogil=True)
def _scaled_features(positions, colors, order, centre, widths):
    """See `sorted_features`; widths = (appearance position, appearance colour, smoothness position)."""
    n = order.shape[0]
    appearance = np.empty((n, 6), np.float32)
    smoothness = np.empty((n, 3), np.float32)
    for i in prange(n):
        p = order[i]
        for a in range(3):
            offset = positions[p, a] - centre[a]
            appearance[i, a] = np.float32(offset / widths[0])
            appearance[i, 3 + a] = np.float32(colors[p, a] / widths[1])
            smoothness[i, a] = np.float32(offset / widths[2])
    return appearance, smoothness


@njit(cache=True, nogil=True, inline="always")
def _spread_bits(value):
    """uint64 with bit b of `value` (< 2^21) moved to bit 3b."""
    x = np.uint64(value) & np.uint64(0x1FFFFF)
    x = (x | (x << np.uint64(32))) & np.uint64(0x1F00000000FFFF)
    x = (x | (x << np.uint64(16))) & np.uint64(0x1F0000FF0000FF)
    x = (x | (x << np.uint64(8))) & np.uint64(0x100F00F00F00F00F)
    x = (x | (x << np.uint64(4))) & np.uint64(0x10C30C30C30C30C3)
    return (x | (x << np.uint64(2))) & np.uint64(0x1249249249249249)


@njit(parallel=True, cache=True, nogil=True)
def _morton_codes(positions, low, cell):
    """Each point's Morton code over cubes of edge `cell` from the corner `low`."""
    n = positions.shape[0]
    top = (1 << MORTON_BITS) - 1
    codes = np.empty(n, np.int64)
    for i in prange(n):
        code = np.uint64(0)
        for a in range(3):
            c = min(int(np.floor((positions[i, a] - low[a]) / cell)), top)
            code |= _spread_bits(c) << np.uint64(a)
        codes[i] = np.int64(code)
    return codes


def morton_order(positions: np.ndarray, cell: float) -> np.ndarray:
    """Permutation visiting the points along a Z-curve over cubes of edge `cell`."""
    positions = np.asarray(positions, dtype=np.float64)
    return radix_argsort(_morton_codes(positions, positions.min(axis=0), float(cell)))


def kernels(positions: np.ndarray, colors: np.ndarray, crf: MappingCrfConfig) -> list[tuple[np.ndarray, float]]:
    """The pairwise kernels in pydensecrf's order, ((V, d) scaled features, Potts weight), those
    of weight 0 left out."""
    return _weighted(crf_features(positions, colors, crf), crf)


def _weighted(features: tuple[np.ndarray, np.ndarray], crf: MappingCrfConfig) -> list[tuple[np.ndarray, float]]:
    """(appearance, smoothness) features paired with their Potts weights, those of weight 0 left out."""
    weights = (float(crf.appearance_weight), float(crf.smoothness_weight))
    return [(f, weight) for f, weight in zip(features, weights) if weight > 0]


def pydensecrf_mean_field(
    unary: np.ndarray, positions: np.ndarray, colors: np.ndarray, crf: MappingCrfConfig
) -> np.ndarray:
    """(V, L) float32 mean-field marginals Q of pydensecrf's DenseCRF, points in the given order."""
    return _pydensecrf(unary, kernels(positions, colors, crf), int(crf.iterations))


def _pydensecrf(unary: np.ndarray, pairs: list[tuple[np.ndarray, float]], iterations: int) -> np.ndarray:
    """pydensecrf's mean field on given kernels ((V, d) features, weight)."""
    n, n_labels = unary.shape
    model = dcrf.DenseCRF(n, n_labels)
    model.setUnaryEnergy(np.ascontiguousarray(unary.T, dtype=np.float32))
    for features, weight in pairs:
        model.addPairwiseEnergy(np.ascontiguousarray(features.T), compat=weight)
    return np.asarray(model.inference(iterations), dtype=np.float32).reshape(n_labels, n).T


@njit(cache=True, nogil=True, inline="always")
def _softmax_row(q, energy):
    """q = exp(energy) normalised, the maximum subtracted first (DenseCRF's expAndNormalize)."""
    top = energy[0]
    for c in range(1, energy.shape[0]):
        top = max(top, energy[c])
    total = np.float32(0)
    for c in range(energy.shape[0]):
        q[c] = np.exp(energy[c] - top)
        total += q[c]
    for c in range(energy.shape[0]):
        q[c] = q[c] / total


@njit(parallel=True, cache=True, nogil=True)
def _softmax(q, energy):
    """Row-wise softmax of an (N, L) energy into q."""
    for p in prange(energy.shape[0]):
        _softmax_row(q[p], energy[p])


@njit(parallel=True, cache=True, nogil=True)
def _potts_update(
    q, base, kernels, grid0, offset0, bary0, alpha0, norm0, factor0, grid1, offset1, bary1, alpha1, norm1, factor1
):
    """One mean-field step after the filtering, per point: energy = base (-unary) minus each
    kernel's message factor * norm * (alpha-weighted sum of its corners), in kernel order, then
    q = softmax(energy). The second kernel's arrays are read only when kernels == 2."""
    n, width = q.shape
    for chunk in prange((n + CHUNK - 1) // CHUNK):
        acc = np.empty(width, np.float32)
        energy = np.empty(width, np.float32)
        for p in range(chunk * CHUNK, min(n, (chunk + 1) * CHUNK)):
            corner_sum(acc, grid0, offset0, bary0, alpha0, p)
            for c in range(width):
                energy[c] = base[p, c] - factor0 * (acc[c] * norm0[p])
            if kernels == 2:
                corner_sum(acc, grid1, offset1, bary1, alpha1, p)
                for c in range(width):
                    energy[c] = energy[c] - factor1 * (acc[c] * norm1[p])
            _softmax_row(q[p], energy)


def mean_field(unary: np.ndarray, positions: np.ndarray, colors: np.ndarray, crf: MappingCrfConfig) -> np.ndarray:
    """(V, L) float32 mean-field marginals Q, points in the given order: DenseCRF.inference with
    each kernel normalised symmetrically by 1 / sqrt(K 1)."""
    return _lattice_mean_field(unary, kernels(positions, colors, crf), int(crf.iterations))


def _lattice_mean_field(unary: np.ndarray, pairs: list[tuple[np.ndarray, float]], iterations: int) -> np.ndarray:
    """The mean field on our lattices (pydensecrf where a kernel has none); see `mean_field`."""
    n, n_labels = unary.shape
    with without_huge_page_advice():
        lattices = [build_lattice(features) for features, _ in pairs]
        if any(lattice is None for lattice in lattices):
            return _pydensecrf(unary, pairs, iterations)
        unary_negated = np.negative(np.asarray(unary, dtype=np.float32))
        q = np.empty_like(unary_negated)
        _softmax(q, unary_negated)  # without kernels the energy stays -unary
        if not lattices or iterations == 0:
            return q
        buffers = [FilterBuffers(lattice, n_labels) for lattice in lattices]
        ones = np.ones((n, 1), np.float32)
        norms = []
        for lattice, buffer in zip(lattices, buffers):
            total = gaussian_filter(lattice, ones, np.empty((n, 1), np.float32), buffer)[:, 0]
            norms.append((1.0 / np.sqrt(total.astype(np.float64) + 1e-20)).astype(np.float32))
        # each kernel: (corner offsets, barycentric weights, alpha, norm, factor = -Potts weight)
        slicing = [
            (lattice.offset, lattice.barycentric, slice_alpha(lattice), norm, np.float32(-weight))
            for lattice, norm, (_, weight) in zip(lattices, norms, pairs)
        ]
        for _ in range(iterations):
            grids = [
                splat_and_blur(lattice, q, buffer, norm) for lattice, buffer, norm in zip(lattices, buffers, norms)
            ]
            first = (grids[0], *slicing[0])
            second = (grids[-1], *slicing[-1])  # the first again where there is one kernel, unread
            _potts_update(q, unary_negated, len(lattices), *first, *second)
        return q


def dense_crf(
    unary: np.ndarray, positions: np.ndarray, colors: np.ndarray, crf: MappingCrfConfig
) -> tuple[np.ndarray, np.ndarray]:
    """unary (V, L) energies (e.g. equation 4), positions (V, 3), colors (V, 3) ->
    (labels (V,) in 0..L-1 = argmax of Q, Q (V, L) mean-field marginals), in the input order."""
    n, n_labels = unary.shape
    if n == 0:
        return np.zeros(0, np.int64), np.zeros((0, n_labels), np.float32)
    order = morton_order(positions, float(crf.smoothness_theta_m))
    pairs = _weighted(sorted_features(positions, colors, order, crf), crf)
    q_sorted = _lattice_mean_field(_gather_float32(np.asarray(unary, np.float64), order), pairs, int(crf.iterations))
    q = _scatter(q_sorted, order)
    return q.argmax(axis=1), q


@njit(parallel=True, cache=True, nogil=True)
def _gather_float32(values, order):
    """values[order] (float64) as float32, in one pass."""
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


@functools.cache
def compile_kernels() -> None:
    """Run the CRF once on a tiny map, once per process. Without numba's cache this compiles the
    lattice passes (tens of seconds; set-up does it, and the machine code is cached beside the
    sources); with it, it loads them, numba's start-up in a fresh process (under a second), which
    `label_voxels` thus keeps out of the seconds it reports for the CRF."""
    rng = np.random.default_rng(0)
    positions, colors = rng.uniform(0, 1, (64, 3)), rng.uniform(0, 255, (64, 3))
    dense_crf(rng.uniform(0, 1, (64, 3)), positions, colors, MappingCrfConfig())

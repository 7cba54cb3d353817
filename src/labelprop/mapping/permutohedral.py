"""Permutohedral lattice filtering (Adams, Baek & Davis 2010), the Gaussian filter inside the
dense CRF's mean field, with the arithmetic of Kraehenbuehl's densecrf code (pydensecrf) and a
different build.

pydensecrf finds lattice vertices and their blur neighbours through a hash table, one random
memory access per lookup, and runs every pass on one thread. Here each vertex key is packed into
one int64 (remainder class in the top field, then the d reduced coordinates), the keys are
sorted by a parallel radix sort, and since a neighbour's key is the vertex key plus a constant
within a remainder class, each axis's neighbours come from one linear merge of sorted arrays.
Splat, blur and slice then run in parallel over lattice vertices or points, each writing only
its own rows: the result does not depend on the thread count. Splatting sums each vertex's
contributions in point order, as pydensecrf does; marginals agree with pydensecrf's to float32
rounding (tests/test_mapping.py).

Keys must fit 63 bits: d fields wide enough for the lattice's extent. A kernel too wide for that
(e.g. positions over kilometres at a 20 cm width) returns None from `build_lattice`, and the
caller falls back to pydensecrf.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

import numba
import numpy as np
from numba import njit, prange

if not {"NUMBA_THREADING_LAYER", "NUMBA_THREADING_LAYER_PRIORITY"} & set(os.environ):
    # OpenMP first: the TBB the wheels find is often too old, and numba warns before moving on
    numba.config.THREADING_LAYER_PRIORITY = ["omp", "workqueue", "tbb"]

TOP_DIGIT_BITS = 11
"""Bits of the radix sort's first (bucketing) pass; the buckets are then sorted in parallel."""

CHUNK = 4096
"""Points per parallel task where a task needs scratch memory."""

KEY_BITS = 63
"""Usable bits of a packed vertex key (int64, sign bit unused)."""


@dataclass(frozen=True)
class Lattice:
    """One kernel's lattice over N points in d feature dimensions (M vertices)."""

    d: int
    vertex_starts: np.ndarray  # (M + 1,) int64: vertex i's contributions are entries starts[i]:starts[i+1]
    entry_point: np.ndarray  # (N (d+1),) int32: the point of each contribution, in vertex then point order
    entry_weight: np.ndarray  # (N (d+1),) float32: its barycentric weight
    offset: np.ndarray  # (N, d+1) int32: the vertex of each of a point's d+1 simplex corners
    barycentric: np.ndarray  # (N, d+1) float32: the point's weight on each corner
    neighbours: np.ndarray  # (d+1, 2, M) int32: blur neighbours along each axis; M = none (a zero row)

    @property
    def n_vertices(self) -> int:
        return len(self.vertex_starts) - 1


@njit(cache=True, nogil=True, inline="always")
def _embed_point(f, scale, q0, rank, barycentric, elevated, rem0, rk, b):
    """One point's simplex (see `_embed`); elevated, rem0, rk, b are scratch."""
    d = f.shape[0]
    down = np.float32(1.0) / np.float32(d + 1)
    up = np.float32(d + 1)
    rk[:] = 0
    b[:] = 0
    sm = np.float32(0)
    for j in range(d, 0, -1):
        cf = f[j - 1] * scale[j - 1]
        elevated[j] = sm - np.float32(j) * cf
        sm += cf
    elevated[0] = sm
    total = np.float32(0)
    for i in range(d + 1):  # the closest remainder-0 point, by rounding
        v = np.float32(np.rint(down * elevated[i]))
        rem0[i] = v * up
        total += v
    for i in range(d):  # rank of each coordinate's offset from it
        di = elevated[i] - rem0[i]
        for j in range(i + 1, d + 1):
            if di < elevated[j] - rem0[j]:
                rk[i] += np.float32(1)
            else:
                rk[j] += np.float32(1)
    for i in range(d + 1):  # bring it back onto the plane
        rk[i] += total
        if rk[i] < 0:
            rk[i] += up
            rem0[i] += up
        elif rk[i] >= up:
            rk[i] -= up
            rem0[i] -= up
    for i in range(d + 1):
        v = (elevated[i] - rem0[i]) * down
        p = d - int(rk[i])
        b[p] += v
        b[p + 1] -= v
    b[0] += np.float32(1) + b[d + 1]
    for i in range(d + 1):
        q0[i] = int(rem0[i]) // (d + 1)
        rank[i] = int(rk[i])
        barycentric[i] = b[i]


@njit(parallel=True, cache=True, nogil=True)
def _embed(features):
    """Elevate each point onto the hyperplane and find its enclosing simplex: (q0 (N, d+1) int32,
    the remainder-0 corner divided by d+1; rank (N, d+1) int32; barycentric (N, d+1) float32)."""
    n, d = features.shape
    scale = np.empty(d, np.float32)
    inv_std_dev = np.float32(math.sqrt(2.0 / 3.0) * (d + 1))
    for i in range(d):
        scale[i] = np.float32(1.0 / math.sqrt((i + 2) * (i + 1)) * inv_std_dev)
    q0 = np.empty((n, d + 1), np.int32)
    rank = np.empty((n, d + 1), np.int32)
    barycentric = np.empty((n, d + 1), np.float32)
    for chunk in prange((n + CHUNK - 1) // CHUNK):  # scratch allocated once per chunk
        elevated = np.empty(d + 1, np.float32)
        rem0 = np.empty(d + 1, np.float32)
        rk = np.empty(d + 1, np.float32)
        b = np.empty(d + 2, np.float32)
        for k in range(chunk * CHUNK, min(n, (chunk + 1) * CHUNK)):
            _embed_point(features[k], scale, q0[k], rank[k], barycentric[k], elevated, rem0, rk, b)
    return q0, rank, barycentric


@njit(parallel=True, cache=True, nogil=True)
def _corner_keys(q0, rank, low, field_bits):
    """Packed key of each point's d+1 corners: remainder r in the top field, then for the first d
    coordinates (coordinate - r) / (d+1) - low, field i at bit i * field_bits."""
    n, dp1 = q0.shape
    d = dp1 - 1
    keys = np.empty(n * dp1, np.int64)
    for k in prange(n):
        for r in range(dp1):
            key = np.int64(r) << np.int64(d * field_bits)
            for i in range(d):
                # corner r of the canonical simplex adds r or r - (d+1) to coordinate i
                q = q0[k, i] - low - (1 if rank[k, i] > d - r else 0)
                key |= np.int64(q) << np.int64(i * field_bits)
            keys[k * dp1 + r] = key
    return keys


@njit(cache=True, nogil=True)
def _sort_segment(keys, order, lo, hi, bits, digit_bits):
    """Stable in-place sort of keys[lo:hi] (and order alongside) on their low `bits` bits."""
    size = hi - lo
    if size < 2 or bits <= 0:
        return
    if size <= 32:
        for a in range(lo + 1, hi):
            key, item = keys[a], order[a]
            b = a - 1
            while b >= lo and keys[b] > key:
                keys[b + 1], order[b + 1] = keys[b], order[b]
                b -= 1
            keys[b + 1], order[b + 1] = key, item
        return
    src_keys, src_order = keys[lo:hi], order[lo:hi]
    dst_keys, dst_order = np.empty(size, np.int64), np.empty(size, np.int32)
    buckets = 1 << digit_bits
    mask = np.int64(buckets - 1)
    shift, passes = 0, 0
    while shift < bits:
        count = np.zeros(buckets + 1, np.int64)
        for i in range(size):
            count[((src_keys[i] >> shift) & mask) + 1] += 1
        for i in range(buckets):
            count[i + 1] += count[i]
        for i in range(size):
            digit = (src_keys[i] >> shift) & mask
            dst_keys[count[digit]], dst_order[count[digit]] = src_keys[i], src_order[i]
            count[digit] += 1
        src_keys, dst_keys = dst_keys, src_keys
        src_order, dst_order = dst_order, src_order
        shift += digit_bits
        passes += 1
    if passes % 2 == 1:
        keys[lo:hi] = src_keys
        order[lo:hi] = src_order


@njit(parallel=True, cache=True, nogil=True)
def _radix_argsort(keys, total_bits):
    """(order, keys[order]) of a stable sort of non-negative keys below 2**total_bits: one pass
    buckets them by their top bits, then the buckets sort in parallel."""
    n = keys.shape[0]
    top_bits = min(TOP_DIGIT_BITS, total_bits)
    low_bits = total_bits - top_bits
    buckets = 1 << top_bits
    count = np.zeros(buckets + 1, np.int64)
    for i in range(n):
        count[(keys[i] >> low_bits) + 1] += 1
    for i in range(buckets):
        count[i + 1] += count[i]
    starts = count.copy()
    order = np.empty(n, np.int32)
    sorted_keys = np.empty(n, np.int64)
    for i in range(n):
        b = keys[i] >> low_bits
        order[count[b]], sorted_keys[count[b]] = i, keys[i]
        count[b] += 1
    passes = (low_bits + TOP_DIGIT_BITS - 1) // TOP_DIGIT_BITS
    digit_bits = max(1, (low_bits + passes - 1) // passes) if passes else 1
    for b in prange(buckets):
        _sort_segment(sorted_keys, order, starts[b], starts[b + 1], low_bits, digit_bits)
    return order, sorted_keys


@njit(cache=True, nogil=True)
def _distinct(sorted_keys):
    """(distinct keys (M,), starts (M + 1,)) of a sorted key array."""
    n = sorted_keys.shape[0]
    starts = np.empty(n + 1, np.int64)
    m = 0
    for s in range(n):
        if s == 0 or sorted_keys[s] != sorted_keys[s - 1]:
            starts[m] = s
            m += 1
    starts[m] = n
    distinct = np.empty(m, np.int64)
    for i in range(m):
        distinct[i] = sorted_keys[starts[i]]
    return distinct, starts[: m + 1].copy()


@njit(parallel=True, cache=True, nogil=True)
def _entries(order, starts, barycentric):
    """Contribution tables in vertex order (point, weight) and each point's corner vertices."""
    n, dp1 = barycentric.shape
    flat = barycentric.reshape(-1)
    entry_point = np.empty(order.shape[0], np.int32)
    entry_weight = np.empty(order.shape[0], np.float32)
    offset = np.empty(n * dp1, np.int32)
    for i in prange(starts.shape[0] - 1):
        for s in range(starts[i], starts[i + 1]):
            e = order[s]
            entry_point[s] = e // dp1
            entry_weight[s] = flat[e]
            offset[e] = i
    return entry_point, entry_weight, offset.reshape(n, dp1)


@njit(parallel=True, cache=True, nogil=True)
def _blur_neighbours(distinct, d, field_bits):
    """Index of each vertex's two neighbours along each of the d+1 lattice axes (M if absent).
    Neighbour 1 is the vertex plus (d, -1, ..., -1) with d on the axis, remainder r-1; neighbour 2
    its mirror, remainder r+1. Within one remainder class that is a constant key offset, so the
    targets ascend and one forward walk finds them all."""
    m = distinct.shape[0]
    out = np.empty((d + 1, 2, m), np.int32)
    top = np.int64(d * field_bits)
    ones = np.int64(0)
    for k in range(d):
        ones += np.int64(1) << np.int64(k * field_bits)
    for task in prange(2 * (d + 1)):
        axis, side = task // 2, task % 2
        unit = (np.int64(1) << np.int64(axis * field_bits)) if axis < d else np.int64(0)
        pointer = 0
        for i in range(m):
            key = distinct[i]
            r = key >> top
            if side == 0:
                target = key - (np.int64(1) << top) + unit if r > 0 else key + (np.int64(d) << top) - (ones - unit)
            else:
                target = key + (np.int64(1) << top) - unit if r < d else key - (np.int64(d) << top) + (ones - unit)
            if i == 0 or (distinct[i - 1] >> top) != r:  # a new remainder class: binary search
                lo, hi = 0, m
                while lo < hi:
                    mid = (lo + hi) // 2
                    if distinct[mid] < target:
                        lo = mid + 1
                    else:
                        hi = mid
                pointer = lo
            else:
                while pointer < m and distinct[pointer] < target:
                    pointer += 1
            out[axis, side, i] = pointer if pointer < m and distinct[pointer] == target else m
    return out


@njit(parallel=True, cache=True, nogil=True)
def _first_entries(order, starts):
    """Each vertex's first contribution, its smallest entry index."""
    m = starts.shape[0] - 1
    first = np.empty(m, np.int64)
    for i in prange(m):
        first[i] = order[starts[i]]
    return first


def radix_argsort(keys: np.ndarray) -> np.ndarray:
    """Stable argsort (int32) of non-negative int64 keys, as np.argsort(kind="stable") gives."""
    if len(keys) == 0:
        return np.zeros(0, np.int32)
    order, _ = _radix_argsort(keys, max(1, int(keys.max()).bit_length()))
    return order


def _first_seen_order(order: np.ndarray, starts: np.ndarray) -> np.ndarray:
    """Vertex ids in the order points first reach them (the order pydensecrf's hash table
    numbers them in)."""
    return radix_argsort(_first_entries(order, starts))


@njit(parallel=True, cache=True, nogil=True)
def _renumber(by_first, starts, entry_point, entry_weight, offset, neighbours):
    """The lattice tables with vertex by_first[j] renamed j."""
    m = by_first.shape[0]
    new_id = np.empty(m + 1, np.int32)
    for j in prange(m):
        new_id[by_first[j]] = j
    new_id[m] = m
    sizes = np.empty(m + 1, np.int64)
    sizes[0] = 0
    for j in range(m):
        sizes[j + 1] = starts[by_first[j] + 1] - starts[by_first[j]]
    new_starts = np.cumsum(sizes)
    new_point = np.empty_like(entry_point)
    new_weight = np.empty_like(entry_weight)
    for j in prange(m):
        old = by_first[j]
        for k in range(new_starts[j + 1] - new_starts[j]):
            new_point[new_starts[j] + k] = entry_point[starts[old] + k]
            new_weight[new_starts[j] + k] = entry_weight[starts[old] + k]
    new_offset = np.empty_like(offset)
    for p in prange(offset.shape[0]):
        for r in range(offset.shape[1]):
            new_offset[p, r] = new_id[offset[p, r]]
    new_neighbours = np.empty_like(neighbours)
    for a in range(neighbours.shape[0]):
        for side in range(2):
            for j in prange(m):
                new_neighbours[a, side, j] = new_id[neighbours[a, side, by_first[j]]]
    return new_starts, new_point, new_weight, new_offset, new_neighbours


def build_lattice(features: np.ndarray) -> Lattice | None:
    """Lattice of (N, d) float32 features already divided by the kernel widths; None when the
    packed keys would not fit 63 bits."""
    features = np.ascontiguousarray(features, dtype=np.float32)
    n, d = features.shape
    q0, rank, barycentric = _embed(features)
    low = int(q0[:, :d].min()) - 2 if n else 0  # margins keep a neighbour's field in range
    span = int(q0[:, :d].max()) + 2 - low if n else 1
    field_bits = max(1, span.bit_length())
    total_bits = d * field_bits + max(1, int(d).bit_length())
    if total_bits > KEY_BITS:
        return None
    keys = _corner_keys(q0, rank, low, field_bits)
    order, sorted_keys = _radix_argsort(keys, total_bits)
    del keys
    distinct, starts = _distinct(sorted_keys)
    del sorted_keys
    entry_point, entry_weight, offset = _entries(order, starts, barycentric)
    neighbours = _blur_neighbours(distinct, d, field_bits)
    # sorted by key, a vertex's contributions come from points all over the map; numbered in the
    # order points first reach them, nearby vertices serve nearby points and the passes run from cache
    starts, entry_point, entry_weight, offset, neighbours = _renumber(
        _first_seen_order(order, starts), starts, entry_point, entry_weight, offset, neighbours
    )
    return Lattice(
        d=d,
        vertex_starts=starts,
        entry_point=entry_point,
        entry_weight=entry_weight,
        offset=offset,
        barycentric=barycentric,
        neighbours=neighbours,
    )


@njit(parallel=True, cache=True, nogil=True)
def _splat(grid, values, scale, entry_point, entry_weight, starts):
    """grid[vertex] = sum over its contributions of weight * (values[point] * scale[point])."""
    width = values.shape[1]
    for i in prange(starts.shape[0] - 1):
        for c in range(width):
            grid[i, c] = 0
        for s in range(starts[i], starts[i + 1]):
            w = entry_weight[s]
            p = entry_point[s]
            g = scale[p]
            for c in range(width):
                grid[i, c] += w * (values[p, c] * g)


@njit(parallel=True, cache=True, nogil=True)
def _blur_axis(new, old, first, second):
    width = old.shape[1]
    half = np.float32(0.5)
    for i in prange(first.shape[0]):
        a, b = first[i], second[i]
        for c in range(width):
            new[i, c] = old[i, c] + half * (old[a, c] + old[b, c])


@njit(cache=True, nogil=True, inline="always")
def corner_sum(acc, grid, offset, barycentric, alpha, p):
    """acc = the alpha-weighted sum of point p's d+1 corner rows of the blurred grid."""
    acc[:] = 0
    for r in range(offset.shape[1]):
        w = barycentric[p, r] * alpha
        o = offset[p, r]
        for c in range(acc.shape[0]):
            acc[c] += w * grid[o, c]


@njit(parallel=True, cache=True, nogil=True)
def _slice(out, grid, offset, barycentric, alpha, scale, factor, base):
    """out[point] = base[point] - factor * scale[point] * (alpha-weighted sum of its corners)."""
    n = offset.shape[0]
    width = out.shape[1]
    for chunk in prange((n + CHUNK - 1) // CHUNK):
        acc = np.empty(width, np.float32)
        for p in range(chunk * CHUNK, min(n, (chunk + 1) * CHUNK)):
            corner_sum(acc, grid, offset, barycentric, alpha, p)
            g = scale[p]
            for c in range(width):
                out[p, c] = base[p, c] - factor * (acc[c] * g)


class FilterBuffers:
    """The two vertex-value buffers one lattice's blur ping-pongs between, allocated once for a
    whole mean field (fresh memory is slow to touch), for values up to `width` wide."""

    def __init__(self, lattice: Lattice, width: int):
        size = (lattice.n_vertices + 1) * width
        self.first = np.empty(size, np.float32)
        self.second = np.empty(size, np.float32)


def slice_alpha(lattice: Lattice) -> np.float32:
    """The slice's correction for the blur's gain: 1 / (1 + 2^-d)."""
    return np.float32(1.0 / (1.0 + 2.0 ** (-lattice.d)))


def splat_and_blur(lattice: Lattice, values: np.ndarray, buffers: FilterBuffers, scale: np.ndarray) -> np.ndarray:
    """The blurred vertex values ((M + 1, width) view into the buffers, the last row zero) of
    scale * values (N, width) float32: splat onto the vertices, then blur along each axis with
    weights (1/2, 1, 1/2)."""
    width = values.shape[1]
    rows = lattice.n_vertices + 1  # the last row stays zero: the absent neighbour
    grid = buffers.first[: rows * width].reshape(rows, width)
    other = buffers.second[: rows * width].reshape(rows, width)
    grid[-1] = 0
    other[-1] = 0
    _splat(grid, values, scale, lattice.entry_point, lattice.entry_weight, lattice.vertex_starts)
    for axis in range(lattice.d + 1):
        _blur_axis(other, grid, lattice.neighbours[axis, 0], lattice.neighbours[axis, 1])
        grid, other = other, grid
    return grid


def gaussian_filter(
    lattice: Lattice,
    values: np.ndarray,
    out: np.ndarray,
    buffers: FilterBuffers,
    scale: np.ndarray | None = None,
    factor: float = -1.0,
    base: np.ndarray | None = None,
) -> np.ndarray:
    """out (N, width) = base - factor * scale * K(scale * values) for float32 values (N, width),
    K the lattice's Gaussian (splat, blur, then slice scaled by alpha). With the defaults
    out = K values."""
    n = values.shape[0]
    scale = np.ones(n, np.float32) if scale is None else scale
    base = np.zeros_like(out) if base is None else base
    grid = splat_and_blur(lattice, values, buffers, scale)
    _slice(out, grid, lattice.offset, lattice.barycentric, slice_alpha(lattice), scale, np.float32(factor), base)
    return out


def set_threads(threads: int) -> None:
    """Threads the lattice passes use (at most the machine's cores); results do not depend on it."""
    numba.set_num_threads(max(1, min(int(threads), numba.config.NUMBA_NUM_THREADS)))

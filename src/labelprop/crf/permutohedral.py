"""Permutohedral lattice filtering (Adams, Baek & Davis 2010), the Gaussian filter inside the
dense CRF's mean field, with the arithmetic of Kraehenbuehl's densecrf code (pydensecrf) and a
different build.

pydensecrf finds lattice vertices and their blur neighbours through one global hash table, a
random memory access per lookup, and runs every pass on one thread. Here each vertex key is
packed into one int64 (remainder class in the top field, then the d reduced coordinates). The
points arrive in spatial order, so nearby points reach the same vertices: a small table per chunk
of points catches most repeats, and only each vertex's first few sightings go to a parallel radix
sort. Vertices are numbered in the order points first reach them (pydensecrf's order, and the one
that keeps each pass's memory accesses close together). Since a neighbour's key is the vertex key
plus a constant within a remainder class, each axis's neighbours come from one linear merge of the
sorted keys. Splat, blur and slice then run in parallel over lattice vertices or points, each
writing only its own rows: the result does not depend on the thread count. Splatting sums each
vertex's contributions in point order, as pydensecrf does; marginals agree with pydensecrf's to
float32 rounding (tests/test_permutohedral.py).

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

LOCAL_BITS = 14
"""Slots of the per-chunk table that catches a vertex seen again by nearby points (2^14)."""

DEDUPE_CHUNK = 8192
"""Points per task of the first de-duplication (a fixed split: results do not depend on threads)."""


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


def radix_argsort(keys: np.ndarray) -> np.ndarray:
    """Stable argsort (int32) of non-negative int64 keys, as np.argsort(kind="stable") gives."""
    if len(keys) == 0:
        return np.zeros(0, np.int32)
    order, _ = _radix_argsort(keys, max(1, int(keys.max()).bit_length()))
    return order


@njit(parallel=True, cache=True, nogil=True)
def _first_sightings(keys, dp1):
    """For each corner entry, an earlier entry of the same key found by a small table of the keys
    nearby points reached (itself if none): (seen (E,) int32, sightings per chunk). Points come
    in spatial order, so most corners are caught here and only a few entries per vertex go on to
    the global sort. A key may still be sighted more than once (table collisions, chunk borders)."""
    entries = keys.shape[0]
    per_chunk = DEDUPE_CHUNK * dp1
    chunks = (entries + per_chunk - 1) // per_chunk
    seen = np.empty(entries, np.int32)
    counts = np.zeros(chunks, np.int64)
    slots = 1 << LOCAL_BITS
    shift = np.uint64(64 - LOCAL_BITS)
    for chunk in prange(chunks):
        slot_key = np.full(slots, -1, np.int64)
        slot_entry = np.empty(slots, np.int32)
        found = 0
        for e in range(chunk * per_chunk, min(entries, (chunk + 1) * per_chunk)):
            key = keys[e]
            h = (np.uint64(key) * np.uint64(0x9E3779B97F4A7C15)) >> shift
            if slot_key[h] == key:
                seen[e] = slot_entry[h]
            else:
                slot_key[h] = key
                slot_entry[h] = e
                seen[e] = e
                found += 1
        counts[chunk] = found
    return seen, counts


@njit(parallel=True, cache=True, nogil=True)
def _sightings(seen, counts, dp1):
    """The entries that were their own sighting, ascending."""
    per_chunk = DEDUPE_CHUNK * dp1
    starts = np.zeros(counts.shape[0] + 1, np.int64)
    for c in range(counts.shape[0]):
        starts[c + 1] = starts[c] + counts[c]
    out = np.empty(starts[-1], np.int32)
    for chunk in prange(counts.shape[0]):
        k = starts[chunk]
        for e in range(chunk * per_chunk, min(seen.shape[0], (chunk + 1) * per_chunk)):
            if seen[e] == e:
                out[k] = e
                k += 1
    return out


@njit(parallel=True, cache=True, nogil=True)
def _gather(values, index):
    """values[index] for 1-D arrays, in parallel."""
    out = np.empty(index.shape[0], values.dtype)
    for i in prange(index.shape[0]):
        out[i] = values[index[i]]
    return out


@njit(parallel=True, cache=True, nogil=True)
def _vertex_ids(sorted_sightings, starts, by_first, entries):
    """The id of each distinct key (by_first: distinct keys in first-seen order), and that id at
    each of its sighting entries."""
    m = by_first.shape[0]
    new_id = np.empty(m, np.int32)
    for j in prange(m):
        new_id[by_first[j]] = j
    at_entry = np.empty(entries, np.int32)
    for i in prange(m):
        for s in range(starts[i], starts[i + 1]):
            at_entry[sorted_sightings[s]] = new_id[i]
    return new_id, at_entry


@njit(parallel=True, cache=True, nogil=True)
def _contributions(offset, barycentric, m, parts):
    """Each vertex's contributions (point, weight), vertices in id order and each vertex's in point
    order: a counting sort of the corner entries by vertex. Each task owns a range of vertex ids
    and scans every entry for its own, so any split gives the same tables."""
    entries = offset.shape[0]
    dp1 = barycentric.shape[1]
    flat = barycentric.reshape(-1)
    starts = np.zeros(m + 1, np.int64)
    for part in prange(parts):
        lo, hi = part * m // parts, (part + 1) * m // parts
        for e in range(entries):
            v = offset[e]
            if lo <= v < hi:
                starts[v + 1] += 1
    for i in range(m):
        starts[i + 1] += starts[i]
    entry_point = np.empty(entries, np.int32)
    entry_weight = np.empty(entries, np.float32)
    cursor = starts[:-1].copy()
    for part in prange(parts):
        lo, hi = part * m // parts, (part + 1) * m // parts
        for e in range(entries):
            v = offset[e]
            if lo <= v < hi:
                s = cursor[v]
                entry_point[s] = e // dp1
                entry_weight[s] = flat[e]
                cursor[v] = s + 1
    return starts, entry_point, entry_weight


@njit(parallel=True, cache=True, nogil=True)
def _blur_neighbours(distinct, d, field_bits, new_id):
    """Id of each vertex's two neighbours along each of the d+1 lattice axes (M if absent), rows
    by vertex id. Neighbour 1 is the vertex plus (d, -1, ..., -1) with d on the axis, remainder
    r-1; neighbour 2 its mirror, remainder r+1. Within one remainder class that is a constant key
    offset, so over the sorted distinct keys the targets ascend and one forward walk finds them."""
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
            out[axis, side, new_id[i]] = new_id[pointer] if pointer < m and distinct[pointer] == target else m
    return out


def build_lattice(features: np.ndarray) -> Lattice | None:
    """Lattice of (N, d) float32 features already divided by the kernel widths, best in spatial
    order (the dense CRF passes them in Morton order); None when the packed keys would not fit 63
    bits or the corner entries int32."""
    features = np.ascontiguousarray(features, dtype=np.float32)
    n, d = features.shape
    if n * (d + 1) > np.iinfo(np.int32).max:  # entries are numbered in int32
        return None
    q0, rank, barycentric = _embed(features)
    low = int(q0[:, :d].min()) - 2 if n else 0  # margins keep a neighbour's field in range
    span = int(q0[:, :d].max()) + 2 - low if n else 1
    field_bits = max(1, span.bit_length())
    total_bits = d * field_bits + max(1, int(d).bit_length())
    if total_bits > KEY_BITS:
        return None
    keys = _corner_keys(q0, rank, low, field_bits)
    del q0, rank
    seen, counts = _first_sightings(keys, d + 1)
    sightings = _sightings(seen, counts, d + 1)
    order, sorted_keys = _radix_argsort(_gather(keys, sightings), total_bits)
    del keys
    distinct, starts = _distinct(sorted_keys)
    sorted_sightings = sightings[order]
    # the sort is stable and sightings ascend, so a key's first sighting is its first entry
    by_first = radix_argsort(sorted_sightings[starts[:-1]].astype(np.int64))
    new_id, at_entry = _vertex_ids(sorted_sightings, starts, by_first, seen.shape[0])
    offset = _gather(at_entry, seen)  # every entry's id: the id at the sighting it was matched to
    vertex_starts, entry_point, entry_weight = _contributions(
        offset, barycentric, len(distinct), numba.get_num_threads()
    )
    neighbours = _blur_neighbours(distinct, d, field_bits, new_id)
    return Lattice(
        d=d,
        vertex_starts=vertex_starts,
        entry_point=entry_point,
        entry_weight=entry_weight,
        offset=offset.reshape(n, d + 1),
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
def _slice(out, grid, offset, barycentric, alpha):
    """out[point] = the alpha-weighted sum of its corners' blurred values."""
    for p in prange(offset.shape[0]):
        corner_sum(out[p], grid, offset, barycentric, alpha, p)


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


def gaussian_filter(lattice: Lattice, values: np.ndarray, out: np.ndarray, buffers: FilterBuffers) -> np.ndarray:
    """out (N, width) = K values for float32 values (N, width), K the lattice's Gaussian (splat,
    blur, then slice scaled by alpha). The mean field folds its normalisation into the splat and
    its slices into its update (labelprop.crf.dense_crf); this plain form gives the
    normalisation itself."""
    grid = splat_and_blur(lattice, values, buffers, np.ones(values.shape[0], np.float32))
    _slice(out, grid, lattice.offset, lattice.barycentric, slice_alpha(lattice))
    return out

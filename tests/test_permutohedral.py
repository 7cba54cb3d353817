"""The permutohedral lattice against pydensecrf's, on clouds small enough to check exhaustively."""

from __future__ import annotations

from dataclasses import replace

import numba
import numpy as np
import pytest

from labelprop.config.mapping import MappingCrfConfig
from labelprop.crf.dense_crf import crf_features, mean_field, pydensecrf_mean_field
from labelprop.crf.permutohedral import DEDUPE_CHUNK, FilterBuffers, build_lattice, gaussian_filter, radix_argsort

CRF = MappingCrfConfig()


def cloud(n=2000, labels=5, seed=0):
    rng = np.random.default_rng(seed)
    points = rng.uniform(0, 1.5, (n, 3))
    truth = (points[:, 0] > 0.7).astype(int) + 2 * (points[:, 1] > 0.7)
    colors = np.clip(rng.uniform(0, 255, (labels, 3))[truth] + rng.normal(0, 8, (n, 3)), 0, 255)
    logits = rng.normal(0, 1, (n, labels))
    logits[np.arange(n), truth] += 1.0
    return -np.log(np.exp(logits) / np.exp(logits).sum(axis=1, keepdims=True)), points, colors


def test_mean_field_matches_pydensecrf_to_float32_rounding():
    unary, points, colors = cloud(3 * DEDUPE_CHUNK + 100)  # several chunks of the first de-duplication
    ours = mean_field(unary, points, colors, CRF)
    theirs = pydensecrf_mean_field(unary, points, colors, CRF)
    assert np.abs(ours - theirs).max() < 1e-5
    np.testing.assert_array_equal(ours.argmax(axis=1), theirs.argmax(axis=1))
    one_kernel = replace(CRF, smoothness_weight=0.0, iterations=2)
    ours = mean_field(unary, points, colors, one_kernel)
    assert np.abs(ours - pydensecrf_mean_field(unary, points, colors, one_kernel)).max() < 1e-5


def test_filter_of_a_single_point_is_its_own_weight_and_spreads_to_near_points_only():
    """One lit point among far ones: the blur reaches its near neighbour, never the far one, and
    a point's response to itself is the same wherever it sits."""
    features = np.array([[0.0, 0.0], [0.3, 0.0], [40.0, 40.0]], np.float32)
    lattice = build_lattice(features)
    values = np.array([[1.0], [0.0], [0.0]], np.float32)
    out = gaussian_filter(lattice, values, np.empty_like(values), FilterBuffers(lattice, 1))
    assert out[0, 0] > out[1, 0] > 0.0 == out[2, 0]
    moved = build_lattice(features + np.float32(7.25))
    out_moved = gaussian_filter(moved, values, np.empty_like(values), FilterBuffers(moved, 1))
    assert out_moved[0, 0] == pytest.approx(out[0, 0], rel=0.2)


def test_results_do_not_depend_on_the_thread_count():
    unary, points, colors = cloud(3000, seed=2)
    threads = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        single = mean_field(unary, points, colors, CRF)
        numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
        many = mean_field(unary, points, colors, CRF)
    finally:
        numba.set_num_threads(threads)
    assert single.tobytes() == many.tobytes()


def test_radix_argsort_is_a_stable_sort():
    rng = np.random.default_rng(3)
    for high in (2, 1 << 20, 1 << 62):
        keys = rng.integers(0, high, 5000, dtype=np.int64)
        np.testing.assert_array_equal(radix_argsort(keys), np.argsort(keys, kind="stable"))
    assert radix_argsort(np.zeros(0, np.int64)).shape == (0,)


def test_a_map_too_wide_for_packed_keys_falls_back_to_pydensecrf():
    unary, points, colors = cloud(500, seed=4)
    points[0] += 1e6  # a voxel a thousand kilometres away: 63 bits cannot hold the lattice's extent
    appearance, _ = crf_features(points, colors, CRF)
    assert build_lattice(appearance) is None
    ours = mean_field(unary, points, colors, CRF)
    np.testing.assert_array_equal(ours, pydensecrf_mean_field(unary, points, colors, CRF))


def test_every_vertex_is_found_once_whatever_order_the_points_come_in():
    """Points in random order defeat the per-chunk table (most corners are sighted again and
    again): the lattice must still hold each vertex once, numbered by first sighting, with each
    entry's vertex and the splat's tables consistent."""
    unary, points, colors = cloud(2 * DEDUPE_CHUNK, seed=5)
    appearance, _ = crf_features(points, colors, CRF)
    lattice = build_lattice(appearance)
    n, dp1 = lattice.offset.shape
    starts, entries = lattice.vertex_starts, lattice.entry_point
    assert starts[-1] == n * dp1 and np.all(np.diff(starts) > 0)
    # first sightings in entry order number the vertices 0, 1, 2, ...
    flat = lattice.offset.reshape(-1)
    _, first = np.unique(flat, return_index=True)
    np.testing.assert_array_equal(np.argsort(first, kind="stable"), np.arange(lattice.n_vertices))
    # the splat's table lists, for each vertex, exactly the points whose corner it is, in order
    for vertex in (0, lattice.n_vertices // 2, lattice.n_vertices - 1):
        listed = entries[starts[vertex] : starts[vertex + 1]]
        np.testing.assert_array_equal(listed, np.flatnonzero((lattice.offset == vertex).any(axis=1)))
    # neighbours are symmetric: b is a's first neighbour along an axis exactly when a is b's second
    for axis in range(dp1):
        first_side, second_side = lattice.neighbours[axis]
        linked = np.flatnonzero(first_side < lattice.n_vertices)
        np.testing.assert_array_equal(second_side[first_side[linked]], linked)

"""Grid Potts alpha-expansion against brute force on small grids."""

import itertools

import numpy as np
import pytest

from labelprop.crf.potts import alpha_expansion, potts_energy


def brute_force(unary, weight):
    height, width, n = unary.shape
    best = min(
        itertools.product(range(n), repeat=height * width),
        key=lambda c: potts_energy(unary, np.array(c).reshape(height, width), weight),
    )
    return np.array(best).reshape(height, width)


@pytest.mark.parametrize("seed", range(6))
def test_two_labels_is_exact(seed):
    rng = np.random.default_rng(seed)
    unary = rng.random((3, 3, 2)) * 3
    weight = float(rng.uniform(0.2, 2.0))
    labels = alpha_expansion(unary, weight, max_cycles=5)
    assert potts_energy(unary, labels, weight) == pytest.approx(potts_energy(unary, brute_force(unary, weight), weight))


@pytest.mark.parametrize("seed", range(6))
def test_three_labels_within_expansion_bound(seed):
    rng = np.random.default_rng(100 + seed)
    unary = rng.random((2, 3, 3)) * 3
    weight = float(rng.uniform(0.2, 2.0))
    labels = alpha_expansion(unary, weight, max_cycles=5)
    optimum = potts_energy(unary, brute_force(unary, weight), weight)
    energy = potts_energy(unary, labels, weight)
    assert optimum - 1e-9 <= energy <= 2 * optimum + 1e-9  # Boykov et al.: factor 2 for Potts
    # a local minimum: no single expansion move lowers the energy further
    assert potts_energy(unary, alpha_expansion(unary, weight, labels=labels, max_cycles=1), weight) == pytest.approx(
        energy
    )


def test_smoothing_removes_an_isolated_pixel_and_keeps_a_large_region():
    unary = np.zeros((6, 6, 2))
    unary[..., 1] = 1.0  # everything prefers label 0 ...
    unary[2, 2] = [1.0, 0.0]  # ... but one pixel prefers 1 by a margin of 1
    assert alpha_expansion(unary, 0.5).max() == 0  # 4 cut edges cost 2 > 1
    assert alpha_expansion(unary, 0.1)[2, 2] == 1  # 4 cut edges cost 0.4 < 1


def test_allowed_mask_is_respected():
    unary = np.zeros((4, 4, 3))
    unary[..., 2] = -5.0
    allowed = np.ones((4, 4, 3), dtype=bool)
    allowed[:, :2, 2] = False
    labels = alpha_expansion(unary, 0.1, labels=np.zeros((4, 4), int), allowed=allowed)
    assert np.all(labels[:, :2] != 2) and np.all(labels[:, 2:] == 2)


def reference_alpha_expansion(unary, weight, labels, allowed, max_cycles, edge_weights=None):
    """The plain algorithm: every move a min-cut over all pixels that may take alpha, pairs to the
    rest written out per move (no fixed-pixel reduction)."""
    import maxflow

    from labelprop.crf.potts import grid_pairs

    height, width, n_labels = unary.shape
    flat, current, ok = (
        unary.reshape(-1, n_labels),
        labels.ravel().astype(np.int64).copy(),
        allowed.reshape(-1, n_labels),
    )
    p, q = grid_pairs(height, width)
    w = np.broadcast_to(weight * (1.0 if edge_weights is None else np.asarray(edge_weights)), p.shape)
    for _ in range(max_cycles):
        moved = 0
        for alpha in range(n_labels):
            active = (current != alpha) & ok[:, alpha]
            idx = np.flatnonzero(active)
            if len(idx) == 0:
                continue
            graph = maxflow.Graph[float]()
            graph.add_nodes(len(idx))
            node = {int(i): k for k, i in enumerate(idx)}
            cost = flat[idx, alpha] - flat[idx, current[idx]]
            for a, b, wab in zip(p, q, w):
                la, lb = current[a], current[b]
                e00, e01, e10 = wab * (la != lb), wab * (la != alpha), wab * (alpha != lb)
                if active[a] and active[b]:
                    cost[node[a]] += e10 - e00
                    cost[node[b]] -= e10
                    graph.add_edge(node[a], node[b], e01 + e10 - e00, 0.0)
                elif active[a]:
                    cost[node[a]] += e10 - e00
                elif active[b]:
                    cost[node[b]] += e01 - e00
            for k, c in enumerate(cost):
                graph.add_tedge(k, max(c, 0.0), max(-c, 0.0))
            graph.maxflow()
            switch = np.array([graph.get_segment(k) == 1 for k in range(len(idx))])
            current[idx[switch]] = alpha
            moved += int(switch.sum())
        if moved == 0:
            break
    return current.reshape(height, width)


def superpixel_case(seed, size=(14, 18), n_labels=4):
    """A frame-like problem: unary constant per block 'superpixel', labels allowed near evidence."""
    rng = np.random.default_rng(seed)
    blocks = rng.random((size[0] // 2 + 1, size[1] // 3 + 1, n_labels))
    unary = -np.repeat(np.repeat(blocks, 2, axis=0), 3, axis=1)[: size[0], : size[1]]
    allowed = rng.random((*size, n_labels)) < 0.6
    start = np.argmin(unary, axis=-1)
    allowed[np.arange(size[0])[:, None], np.arange(size[1]), start] = True
    allowed[:4, :5] = False  # a fixed corner, allowed only its start label
    allowed[:4, :5, 0] = True
    start[:4, :5] = 0
    return unary, start, allowed


@pytest.mark.parametrize("seed", range(5))
@pytest.mark.parametrize("contrast", [False, True])
def test_reduction_to_free_pixels_gives_the_plain_algorithms_labels(seed, contrast):
    unary, start, allowed = superpixel_case(seed)
    n_pairs = unary.shape[0] * (unary.shape[1] - 1) + (unary.shape[0] - 1) * unary.shape[1]
    factors = np.random.default_rng(seed).uniform(0.1, 1.0, n_pairs) if contrast else None
    weight = 0.3
    ours = alpha_expansion(unary, weight, labels=start, allowed=allowed, max_cycles=3, edge_weights=factors)
    plain = reference_alpha_expansion(unary, weight, start, allowed, 3, factors)
    assert np.array_equal(ours, plain)
    assert np.all(ours[:4, :5] == 0)  # fixed pixels keep their only label


@pytest.mark.parametrize("weight", [-1.0, -1e-9, float("nan"), float("inf")])
def test_a_negative_or_non_finite_potts_weight_is_refused(weight):
    unary = np.zeros((3, 3, 2))
    with pytest.raises(ValueError, match="Potts weight must be a finite number >= 0"):
        alpha_expansion(unary, weight)


def test_a_negative_edge_factor_is_refused():
    unary = np.zeros((3, 3, 2))
    factors = np.ones(12)
    factors[5] = -0.5
    with pytest.raises(ValueError, match="edge weights must be >= 0"):
        alpha_expansion(unary, 1.0, edge_weights=factors)


def test_contrast_factors_are_the_float_formula_to_the_bit():
    """Integer squared differences and one exponential per distinct value give exactly
    exp(-||dLab||^2 / (2 mean)) computed in floats pixel by pixel; a flat frame costs every cut alike."""
    import cv2

    from labelprop.crf.contrast import contrast_factors

    rng = np.random.default_rng(3)
    for shape in ((48, 64, 3), (1, 7, 3), (9, 1, 3)):
        color = rng.integers(0, 256, shape, dtype=np.uint8)
        lab = cv2.cvtColor(color, cv2.COLOR_RGB2LAB).astype(np.float64)
        squared = np.concatenate(
            [((lab[:, 1:] - lab[:, :-1]) ** 2).sum(axis=-1).ravel(), ((lab[1:] - lab[:-1]) ** 2).sum(axis=-1).ravel()]
        )
        expected = np.exp(-squared / (2.0 * squared.mean()))
        assert np.array_equal(contrast_factors(color), expected)
    flat = np.full((5, 6, 3), 90, np.uint8)
    assert np.array_equal(contrast_factors(flat), np.ones(5 * 5 + 4 * 6))

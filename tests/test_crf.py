"""Grid Potts alpha-expansion against brute force on small grids."""

import itertools

import numpy as np
import pytest

from labelprop.crf import alpha_expansion, potts_energy


def brute_force(unary, weight):
    height, width, n = unary.shape
    best = min(itertools.product(range(n), repeat=height * width), key=lambda c: potts_energy(unary, np.array(c).reshape(height, width), weight))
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
    assert potts_energy(unary, alpha_expansion(unary, weight, labels=labels, max_cycles=1), weight) == pytest.approx(energy)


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

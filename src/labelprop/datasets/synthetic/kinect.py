"""Kinect-like depth measurement: what a structured-light sensor reports for a true z-depth.

Axial noise grows with the square of distance (Nguyen, Izadi and Lovell 2012, "Modeling
Kinect sensor noise for improved 3D reconstruction and tracking"); readings are millimetres;
surfaces out of range, seen at grazing angles, or just behind a depth edge (where the
projector's pattern is shadowed) give no reading, written 0.
"""

from __future__ import annotations

import numpy as np

from labelprop.datasets.synthetic.noise import STANDARD_NORMAL
from labelprop.datasets.synthetic.settings import SyntheticSettings

EDGE_JUMP = 0.05
"""A neighbour nearer by more than this fraction of the depth marks a depth edge."""


def axial_noise_std(z: np.ndarray) -> np.ndarray:
    """Std of the depth error in metres at z-depth z metres (Nguyen et al. 2012, Eq. 3)."""
    return 0.0012 + 0.0019 * (z - 0.4) ** 2


def behind_depth_edge(z: np.ndarray) -> np.ndarray:
    """Pixels with a 4-neighbour nearer than them by more than EDGE_JUMP * z."""
    edge = np.zeros(z.shape, dtype=bool)
    threshold = EDGE_JUMP * z
    down = z[1:, :] - z[:-1, :]
    edge[1:, :] |= down > threshold[1:, :]
    edge[:-1, :] |= -down > threshold[:-1, :]
    right = z[:, 1:] - z[:, :-1]
    edge[:, 1:] |= right > threshold[:, 1:]
    edge[:, :-1] |= -right > threshold[:, :-1]
    return edge


def measure_depth(
    z: np.ndarray, cos_incidence: np.ndarray, rng: np.random.Generator, settings: SyntheticSettings
) -> np.ndarray:
    """(H, W) uint16 depth in millimetres (0 = no reading) from true z-depth in metres and the
    |cosine| of the angle between viewing ray and surface normal."""
    valid = (z >= settings.depth_min) & (z <= settings.depth_max) & (cos_incidence >= settings.grazing_cos)
    if settings.edge_dropout > 0:
        edge = behind_depth_edge(z)
        valid[edge] &= rng.random(int(edge.sum()), dtype=np.float32) >= settings.edge_dropout
    measured = z
    if settings.depth_noise:
        measured = z + axial_noise_std(z) * STANDARD_NORMAL.sample(rng, z.size).reshape(z.shape)
    millimetres = np.clip(np.rint(measured * 1000), 1, np.iinfo(np.uint16).max).astype(np.uint16)
    millimetres[~valid] = 0
    return millimetres

"""Fully connected CRF over the map's voxels (paper 2, equations 3, 5-7), mean-field inference
with pydensecrf2's arbitrary-feature API (Kraehenbuehl & Koltun's permutohedral filtering).

Pairwise = Potts compatibility times
    w1 exp(-|p_i - p_j|^2 / 2 theta_alpha^2 - |I_i - I_j|^2 / 2 theta_beta^2)   appearance
  + w2 exp(-|p_i - p_j|^2 / 2 theta_gamma^2)                                    smoothness
with p the voxel's 3D position (metres) and I its RGB colour (0..255).
"""

from __future__ import annotations

import numpy as np
import pydensecrf.densecrf as dcrf


def crf_features(positions: np.ndarray, colors: np.ndarray, params: dict) -> tuple[np.ndarray, np.ndarray]:
    """(appearance (6, V), smoothness (3, V)) float32 feature rows scaled by the kernel widths,
    so the Gaussian in feature space has unit width."""
    pos = np.asarray(positions, dtype=np.float64)
    pos = pos - pos.mean(axis=0) if len(pos) else pos  # float32 keeps precision near the origin
    appearance = np.concatenate([pos / params["appearance_theta_m"], np.asarray(colors, np.float64) / params["appearance_theta_color"]], axis=1)
    smoothness = pos / params["smoothness_theta_m"]
    return np.ascontiguousarray(appearance.T, dtype=np.float32), np.ascontiguousarray(smoothness.T, dtype=np.float32)


def dense_crf(unary: np.ndarray, positions: np.ndarray, colors: np.ndarray, params: dict) -> tuple[np.ndarray, np.ndarray]:
    """unary (V, L) energies (e.g. equation 4), positions (V, 3), colors (V, 3) ->
    (labels (V,) in 0..L-1 = argmax of Q, Q (V, L) mean-field marginals)."""
    n, n_labels = unary.shape
    if n == 0:
        return np.zeros(0, np.int64), np.zeros((0, n_labels), np.float32)
    crf = dcrf.DenseCRF(n, n_labels)
    crf.setUnaryEnergy(np.ascontiguousarray(unary.T, dtype=np.float32))
    appearance, smoothness = crf_features(positions, colors, params)
    if params["appearance_weight"] > 0:
        crf.addPairwiseEnergy(appearance, compat=float(params["appearance_weight"]))
    if params["smoothness_weight"] > 0:
        crf.addPairwiseEnergy(smoothness, compat=float(params["smoothness_weight"]))
    q = np.asarray(crf.inference(int(params["iterations"])), dtype=np.float32).reshape(n_labels, n).T
    return q.argmax(axis=1), q

"""Potts model on the 4-connected pixel grid, minimised by alpha-expansion (Boykov et al. 2001).

Paper 1 (III-B) labels every pixel of a frame by minimising sum_i theta_i(x_i) + sum_ij b [x_i != x_j]
with graph cuts. Each expansion move is one s-t min-cut (PyMaxflow), built only over the pixels
that may take the label being expanded: with `allowed` restricting labels per pixel, a warm
start from the unary minimum and a bound on the cycles, a 640x480 frame takes a fraction of a
second instead of the ~20 s of a naive full expansion over 11 labels.
"""

from __future__ import annotations

import maxflow
import numpy as np


def potts_energy(unary: np.ndarray, labels: np.ndarray, weight: float, edge_weights: np.ndarray | None = None) -> float:
    """Energy of a labelling: unary (H, W, L), labels (H, W) ints, Potts weight per cut edge
    (times edge_weights, in `grid_pairs` order, when given)."""
    data = np.take_along_axis(unary, labels[..., None].astype(np.int64), axis=-1).sum()
    if edge_weights is None:
        cuts = np.count_nonzero(labels[:, 1:] != labels[:, :-1]) + np.count_nonzero(labels[1:] != labels[:-1])
        return float(data + weight * cuts)
    cut = np.concatenate([(labels[:, 1:] != labels[:, :-1]).ravel(), (labels[1:] != labels[:-1]).ravel()])
    return float(data + weight * float(np.sum(edge_weights[cut], dtype=np.float64)))


def grid_pairs(height: int, width: int) -> tuple[np.ndarray, np.ndarray]:
    """Flat indices (p, q) of every 4-connected neighbour pair, right then down."""
    index = np.arange(height * width, dtype=np.int64).reshape(height, width)
    p = np.concatenate([index[:, :-1].ravel(), index[:-1].ravel()])
    q = np.concatenate([index[:, 1:].ravel(), index[1:].ravel()])
    return p, q


def _sum(index: np.ndarray, values: np.ndarray, n: int) -> np.ndarray:
    return np.bincount(index, values, minlength=n).astype(np.float64, copy=False)


def expansion_move(unary: np.ndarray, labels: np.ndarray, alpha: int, weight, active: np.ndarray, pairs) -> int:
    """One optimal alpha-expansion over the `active` pixels (flat masks); updates `labels` in place.

    weight: the Potts weight, a number or one value per pair of `pairs` (contrast-sensitive).

    Binary variable x = 1 switches a pixel to alpha. For a pair (p, q) with current labels
    (a, b): E00 = w[a != b], E01 = w[a != alpha], E10 = w[alpha != b], E11 = 0, written as
    E00 + (E10 - E00) x_p + (E11 - E10) x_q + (E01 + E10 - E00 - E11)(1 - x_p) x_q;
    the last coefficient is >= 0 for the Potts metric, so the move is a min-cut.
    Returns how many pixels switched.
    """
    idx = np.flatnonzero(active)
    n = len(idx)
    if n == 0:
        return 0
    node = np.full(labels.size, -1, dtype=np.int64)
    node[idx] = np.arange(n)
    cost0 = unary[idx, labels[idx]].astype(np.float64)
    cost1 = unary[idx, alpha].astype(np.float64)
    p_all, q_all = pairs
    touch = active[p_all] | active[q_all]
    p, q = p_all[touch], q_all[touch]
    if not np.isscalar(weight):
        weight = np.asarray(weight)[touch]
    fp, fq = labels[p], labels[q]
    e00 = weight * (fp != fq)
    e01 = weight * (fp != alpha)
    e10 = weight * (fq != alpha)
    ap, aq = active[p], active[q]
    both = ap & aq
    only_p = ap & ~aq  # q keeps its label: E(x_p, 0)
    only_q = aq & ~ap  # p keeps its label: E(0, x_q)
    cost0 += _sum(node[p[only_p]], e00[only_p], n) + _sum(node[q[only_q]], e00[only_q], n)
    cost1 += _sum(node[p[only_p]], e10[only_p], n) + _sum(node[q[only_q]], e01[only_q], n)
    # both free: linear parts (E10 - E00) on x_p and (0 - E10) on x_q, plus the pairwise edge p -> q
    cost1 += _sum(node[p[both]], (e10 - e00)[both], n) - _sum(node[q[both]], e10[both], n)
    graph = maxflow.Graph[float](n, int(both.sum()))
    nodes = graph.add_nodes(n)
    nodes = np.arange(nodes, nodes + n) if np.isscalar(nodes) else np.asarray(nodes)
    coupling = (e01 + e10 - e00)[both]
    if len(coupling):
        graph.add_edges(node[p[both]], node[q[both]], coupling, np.zeros_like(coupling))
    diff = cost1 - cost0
    graph.add_grid_tedges(nodes, np.maximum(diff, 0.0), np.maximum(-diff, 0.0))
    graph.maxflow()
    switch = graph.get_grid_segments(nodes)  # True: sink side, x = 1
    labels[idx[switch]] = alpha
    return int(switch.sum())


def alpha_expansion(
    unary: np.ndarray,
    weight: float,
    labels: np.ndarray | None = None,
    allowed: np.ndarray | None = None,
    max_cycles: int = 2,
    edge_weights: np.ndarray | None = None,
) -> np.ndarray:
    """Minimise a grid Potts energy; returns (H, W) int32 labels indexing unary's last axis.

    unary: (H, W, L) costs. labels: initial labelling (default: per-pixel unary minimum).
    allowed: optional (H, W, L) bool, which labels each pixel may take (the initial label
    must be allowed). max_cycles: passes over all labels (each stops early when nothing moves).
    edge_weights: optional per-pair factors on `weight`, in `grid_pairs` order (right pairs, then
    down pairs): a contrast-sensitive Potts term.
    """
    height, width, n_labels = unary.shape
    flat_unary = unary.reshape(-1, n_labels)
    if labels is None:
        current = np.argmin(flat_unary, axis=1).astype(np.int64)
    else:
        current = np.asarray(labels, dtype=np.int64).ravel().copy()
    flat_allowed = None if allowed is None else allowed.reshape(-1, n_labels)
    pairs = grid_pairs(height, width)
    pair_weight = weight if edge_weights is None else weight * np.asarray(edge_weights, dtype=np.float64)
    for _ in range(max(1, int(max_cycles))):
        moved = 0
        for alpha in range(n_labels):
            active = current != alpha
            if flat_allowed is not None:
                active &= flat_allowed[:, alpha]
            moved += expansion_move(flat_unary, current, alpha, pair_weight, active, pairs)
        if moved == 0:
            break
    return current.reshape(height, width).astype(np.int32)

"""Grid Potts alpha-expansion the plain way: every move a min-cut over every pixel that may take
alpha, the pairs to kept pixels written out per move. The reference the optimised
labelprop.crf.potts must reproduce label for label (tests/test_crf.py, tests/test_propagation.py)."""

import maxflow
import numpy as np

from labelprop.crf.potts import grid_pairs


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


def plain_alpha_expansion(unary, weight, labels=None, allowed=None, max_cycles=2, edge_weights=None):
    """labelprop.crf.alpha_expansion's arguments and answer, the plain way."""
    n_labels = unary.shape[-1]
    flat = unary.reshape(-1, n_labels)
    current = np.argmin(flat, axis=1) if labels is None else np.asarray(labels).ravel()
    current = current.astype(np.int64)  # a copy: labels stay as given
    pairs = grid_pairs(*unary.shape[:2])
    pair_weight = weight if edge_weights is None else weight * np.asarray(edge_weights, dtype=np.float64)
    for _ in range(max(1, int(max_cycles))):
        moved = 0
        for alpha in range(n_labels):
            active = (current != alpha) & (True if allowed is None else allowed.reshape(-1, n_labels)[:, alpha])
            moved += expansion_move(flat, current, alpha, pair_weight, active, pairs)
        if moved == 0:
            break
    return current.reshape(unary.shape[:2]).astype(np.int32)

"""Potts model on the 4-connected pixel grid, minimised by alpha-expansion (Boykov et al. 2001).

Paper 1 (III-B) labels every pixel of a frame by minimising sum_i theta_i(x_i) + sum_ij b [x_i != x_j]
with graph cuts. Each expansion move is one s-t min-cut (PyMaxflow). Two reductions keep a
640x480 frame well under a second without changing the result:

- pixels allowed a single label never move, so they leave the problem once: each pair between
  such a fixed pixel and a free one becomes a unary term of the free pixel (`FreePixels`);
- each move is built only over the free pixels that may take the label being expanded.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import maxflow
import numpy as np


def potts_energy(unary: np.ndarray, labels: np.ndarray, weight: float, edge_weights: np.ndarray | None = None) -> float:
    """Energy of a labelling: unary (H, W, L), labels (H, W) ints, Potts weight per cut edge
    (times edge_weights, in `grid_pairs` order, when given)."""
    data = np.take_along_axis(unary, labels[..., None].astype(np.int64), axis=-1).sum()
    if edge_weights is None:
        return float(data + weight * cut_pairs(labels))
    cut = np.concatenate([(labels[:, 1:] != labels[:, :-1]).ravel(), (labels[1:] != labels[:-1]).ravel()])
    return float(data + weight * float(np.sum(edge_weights[cut], dtype=np.float64)))


def cut_pairs(labels: np.ndarray) -> np.int64:
    """4-connected neighbour pairs of an (H, W) labelling with different labels (a numpy integer,
    so energies keep float64 arithmetic)."""
    return np.count_nonzero(labels[:, 1:] != labels[:, :-1]) + np.count_nonzero(labels[1:] != labels[:-1])


@lru_cache(maxsize=4)
def grid_pairs(height: int, width: int) -> tuple[np.ndarray, np.ndarray]:
    """Flat indices (p, q) of every 4-connected neighbour pair, right then down (read-only,
    shared by every frame of a size)."""
    index = np.arange(height * width, dtype=np.int64).reshape(height, width)
    p = np.concatenate([index[:, :-1].ravel(), index[:-1].ravel()])
    q = np.concatenate([index[:, 1:].ravel(), index[1:].ravel()])
    p.flags.writeable = q.flags.writeable = False
    return p, q


def more_than_one(allowed: np.ndarray) -> np.ndarray:
    """(N,) bool: rows of an (N, L) bool array with at least two True (a column loop beats a
    row reduction over a short last axis)."""
    seen, twice = allowed[:, 0].copy(), np.zeros(len(allowed), dtype=bool)
    for column in range(1, allowed.shape[1]):
        twice |= seen & allowed[:, column]
        seen |= allowed[:, column]
    return twice


@dataclass
class FreePixels:
    """The pixels that may change label, as a Potts problem of their own.

    pixels: flat indices into the frame; unary (n, L) float64 with every pair to a fixed pixel of
    label b folded in as + w [l != b] (up to a constant per pixel, which no move sees); allowed
    (n, L) or None; p, q, weight: the pairs with both ends free, in local indices, and their
    Potts weight (one number for a plain Potts term, one per pair for a contrast-sensitive one).
    """

    pixels: np.ndarray
    unary: np.ndarray
    allowed: np.ndarray | None
    p: np.ndarray
    q: np.ndarray
    weight: float | np.ndarray

    @classmethod
    def of(cls, flat_unary, labels, flat_allowed, pairs, pair_weight) -> "FreePixels":
        n_pixels, n_labels = flat_unary.shape
        free = np.ones(n_pixels, dtype=bool) if flat_allowed is None else more_than_one(flat_allowed)
        pixels = np.flatnonzero(free)
        local = np.full(n_pixels, -1, dtype=np.int64)
        local[pixels] = np.arange(len(pixels))
        p, q = pairs
        uniform = np.isscalar(pair_weight)
        free_p, free_q = free[p], free[q]
        unary = flat_unary[pixels].astype(np.float64)
        for near, far, mask in ((p, q, free_p & ~free_q), (q, p, free_q & ~free_p)):
            # + w [l != b] = w - w [l == b]: the constant w per pixel changes no move's choice
            slot = local[near[mask]] * n_labels + labels[far[mask]]
            if uniform:
                unary -= float(pair_weight) * np.bincount(slot, minlength=unary.size).reshape(unary.shape)
            else:
                unary -= np.bincount(slot, pair_weight[mask], minlength=unary.size).reshape(unary.shape)
        both = free_p & free_q
        allowed = None if flat_allowed is None else flat_allowed[pixels]
        weight = float(pair_weight) if uniform else np.ascontiguousarray(pair_weight[both], dtype=np.float64)
        return cls(pixels, unary, allowed, local[p[both]], local[q[both]], weight)


def expansion_move(problem: FreePixels, labels: np.ndarray, alpha: int) -> int:
    """One optimal alpha-expansion over the free pixels that may take alpha; updates `labels`
    (the free pixels' current labels) in place and returns how many pixels switched.

    Binary variable x = 1 switches a pixel to alpha. For a pair (p, q) with current labels
    (a, b) and weight w: E00 = w[a != b], E01 = w[a != alpha], E10 = w[alpha != b], E11 = 0,
    written as E00 + (E10 - E00) x_p + (E11 - E10) x_q + (E01 + E10 - E00 - E11)(1 - x_p) x_q;
    the last coefficient is >= 0 for the Potts metric, so the move is a min-cut. A pair with one
    end kept (x = 0 fixed) adds E(x_p, 0) - E00 or E(0, x_q) - E00 to the free end's cost of
    switching.
    """
    active = labels != alpha
    if problem.allowed is not None:
        active &= problem.allowed[:, alpha]
    idx = np.flatnonzero(active)
    n = len(idx)
    if n == 0:
        return 0
    node = np.cumsum(active) - 1  # local index -> node id, valid where active
    p, q, w = problem.p, problem.q, problem.weight
    ap, aq = active[p], active[q]
    touch = ap | aq
    p, q, ap, aq = p[touch], q[touch], ap[touch], aq[touch]
    if not np.isscalar(w):
        w = w[touch]
    lp, lq = labels[p], labels[q]
    e00 = w * (lp != lq)
    # cost of switching: alpha's unary minus the current label's, plus each pair's linear part
    switch_cost = problem.unary[idx, alpha] - problem.unary[idx, labels[idx]]
    to_p = w * (lq != alpha) - e00  # E10 - E00, whether or not q is free
    to_q = np.where(ap, -w, w * (lp != alpha) - e00)  # E11 - E10 with p free, E01 - E00 with p kept
    switch_cost += np.bincount(node[p[ap]], to_p[ap], minlength=n) + np.bincount(node[q[aq]], to_q[aq], minlength=n)
    both = ap & aq
    coupling = (2.0 * w - e00)[both]  # E01 + E10 - E00 with both labels != alpha
    p, q = p[both], q[both]
    graph = maxflow.Graph[float](n, len(coupling))
    nodes = graph.add_nodes(n)
    nodes = np.arange(nodes, nodes + n) if np.isscalar(nodes) else np.asarray(nodes)
    if len(coupling):
        graph.add_edges(node[p], node[q], coupling, np.zeros_like(coupling))
    graph.add_grid_tedges(nodes, np.maximum(switch_cost, 0.0), np.maximum(-switch_cost, 0.0))
    graph.maxflow()
    switch = graph.get_grid_segments(nodes)  # True: sink side, x = 1
    labels[idx[switch]] = alpha
    return int(np.count_nonzero(switch))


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

    The weight (and every edge factor) must be finite and >= 0: an expansion move is a min-cut only
    for a metric pairwise term, and a negative one would be minimised wrongly without a word.
    """
    if not (np.isfinite(weight) and weight >= 0):
        raise ValueError(f"Potts weight must be a finite number >= 0 (crf.potts), found {weight}")
    if edge_weights is not None and np.size(edge_weights) and not (np.min(edge_weights) >= 0):
        raise ValueError("Potts edge weights must be >= 0 (a contrast term's factors), found a negative or NaN one")
    height, width, n_labels = unary.shape
    flat_unary = unary.reshape(-1, n_labels)
    if labels is None:
        current = np.argmin(flat_unary, axis=1).astype(np.int64)
    else:
        current = np.asarray(labels, dtype=np.int64).ravel().copy()
    flat_allowed = None if allowed is None else allowed.reshape(-1, n_labels)
    pair_weight = float(weight) if edge_weights is None else weight * np.asarray(edge_weights, dtype=np.float64)
    problem = FreePixels.of(flat_unary, current, flat_allowed, grid_pairs(height, width), pair_weight)
    free_labels = current[problem.pixels].astype(np.uint8 if n_labels <= 256 else np.int64)
    for _ in range(max(1, int(max_cycles))):
        moved = sum(expansion_move(problem, free_labels, alpha) for alpha in range(n_labels))
        if moved == 0:
            break
    current[problem.pixels] = free_labels
    return current.reshape(height, width).astype(np.int32)

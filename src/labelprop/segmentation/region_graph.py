"""Felzenszwalb-Huttenlocher merging on a region graph, the step StreamGBH repeats per level.

Nodes are regions with a colour histogram and a size; an edge joins two regions that touch in
space or overlap in time, weighted by the chi-squared distance of their histograms. Kruskal
order with the adaptive threshold Int(C) + tau / |C| decides each merge. Anchor nodes (regions
of the previous streaming window, already final) never merge with each other.
"""

from __future__ import annotations

import numpy as np

from labelprop.arrays import distinct


def adjacency_pairs(labels: np.ndarray) -> np.ndarray:
    """Unique unordered pairs (a, b), a < b, of labels that touch horizontally or vertically."""
    a = np.concatenate([labels[:, :-1].reshape(-1), labels[:-1, :].reshape(-1)])
    b = np.concatenate([labels[:, 1:].reshape(-1), labels[1:, :].reshape(-1)])
    return unique_pairs(a, b)


def overlap_pairs(first: np.ndarray, second: np.ndarray) -> np.ndarray:
    """Unique pairs (a, b) of labels of two maps that share a pixel (a from first, b from second)."""
    return unique_pairs(first.reshape(-1), second.reshape(-1), ordered=True)


def unique_pairs(a: np.ndarray, b: np.ndarray, ordered: bool = False) -> np.ndarray:
    a, b = a.astype(np.int64), b.astype(np.int64)
    if not ordered:
        a, b = np.minimum(a, b), np.maximum(a, b)
        keep = a != b
        a, b = a[keep], b[keep]
    if not len(a):
        return np.zeros((0, 2), dtype=np.int64)
    span = int(max(a.max(), b.max())) + 1
    keys = distinct(a * span + b)
    return np.stack([keys // span, keys % span], axis=1)


def chi_squared(h1: np.ndarray, h2: np.ndarray, channels: int = 3) -> np.ndarray:
    """Mean over channels of 0.5 * sum (p - q)^2 / (p + q) for per-channel normalised histograms."""
    total = h1 + h2
    terms = np.divide((h1 - h2) ** 2, total, out=np.zeros_like(total, dtype=float), where=total > 0)
    return 0.5 * terms.sum(axis=1) / channels


def normalise(histograms: np.ndarray, channels: int = 3) -> np.ndarray:
    """Counts (n, channels * bins) -> each channel's histogram sums to one."""
    n, width = histograms.shape
    per = histograms.reshape(n, channels, width // channels).astype(float)
    sums = per.sum(axis=2, keepdims=True)
    return (per / np.maximum(sums, 1e-12)).reshape(n, width)


def fh_merge(
    n: int, edges: np.ndarray, weights: np.ndarray, sizes: np.ndarray, tau: float, anchors: np.ndarray | None = None
) -> np.ndarray:
    """Component root of each of n nodes after FH merging; `anchors` flags nodes that may not
    share a component with another anchor."""
    parent = list(range(n))
    internal = [0.0] * n
    size = [float(s) for s in sizes]
    anchored = [False] * n if anchors is None else [bool(x) for x in anchors]

    def find(x: int) -> int:
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    order = np.argsort(weights, kind="stable")
    for a, b, w in zip(edges[order, 0].tolist(), edges[order, 1].tolist(), weights[order].tolist()):
        ra, rb = find(a), find(b)
        if ra == rb or (anchored[ra] and anchored[rb]):
            continue
        if w <= min(internal[ra] + tau / size[ra], internal[rb] + tau / size[rb]):
            if size[ra] < size[rb]:
                ra, rb = rb, ra
            parent[rb] = ra
            size[ra] += size[rb]
            internal[ra] = w
            anchored[ra] = anchored[ra] or anchored[rb]
    return np.array([find(x) for x in range(n)], dtype=np.int64)

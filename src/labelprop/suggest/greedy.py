"""Greedy choice of the frames to annotate next, under the way propagation uses keyframes.

Propagation labels a frame from its two nearest annotated keyframes, one before and one after
(labelprop.propagation.keyframes). Annotating frame k between keyframes L and R therefore
makes k a source of every frame strictly between L and R, and those frames' pixels that k sees
in 3D can be labelled from it. The gain of k is the need (1 - propagation confidence, or 1
where none is known) of exactly those pixels, summed: the expected number of pixels that turn
from unlabelled or doubtful into propagated. The best k is taken, the need of what it sees in
(L, R) drops to zero, and the two new intervals are scored again; the rest stay as they were,
so each step costs only the interval it splits. (The frames in (L, k) lose R as a source; what
only R saw of them is not counted back as lost.)
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass

import numpy as np

from labelprop.suggest.footprints import Footprints


@dataclass
class Pick:
    frame_id: str
    gain: float  # sampled pixels (times the stride: pixels of the video) that the frame newly labels
    share: float  # gain as a share of all measured pixels of the video


def _cover(prints: Footprints, need: np.ndarray, k: int, lo: int, hi: int) -> None:
    """Zero the need of rows lo..hi-1 on the voxels row k sees (k becomes their source)."""
    seen = prints.seen
    mask = np.zeros(seen.shape[1], bool)
    mask[seen.indices[seen.indptr[k] : seen.indptr[k + 1]]] = True
    start, stop = seen.indptr[lo], seen.indptr[hi]
    need[start:stop][mask[seen.indices[start:stop]]] = 0.0


def _interval_gains(prints: Footprints, need: np.ndarray, lo: int, hi: int) -> np.ndarray:
    """Gain of each row in lo..hi-1 if annotated: need it sees, summed over the rows lo..hi-1."""
    seen = prints.seen
    start, stop = seen.indptr[lo], seen.indptr[hi]
    total = np.bincount(seen.indices[start:stop], weights=need[start:stop], minlength=seen.shape[1])
    hits = total[seen.indices[start:stop]]
    rows = np.repeat(np.arange(hi - lo), np.diff(seen.indptr[lo : hi + 1]))
    return np.bincount(rows, weights=hits, minlength=hi - lo)


def bounds(keys: list[int], k: int, n: int) -> tuple[int, int]:
    """Rows (lo, hi) whose sources include row k: strictly between its neighbouring keyframes
    (k itself included: annotating it labels it)."""
    at = bisect.bisect_left(keys, k)
    lo = keys[at - 1] + 1 if at > 0 else 0
    hi = keys[at] if at < len(keys) else n
    return lo, hi


def greedy_picks(prints: Footprints, annotated: list[str], budget: int, known_need: bool = False) -> list[Pick]:
    """The `budget` frames that most raise the expected propagated pixels, best first.

    known_need: the need already says what the annotated keyframes cover (it comes from a
    propagation run's confidence); otherwise their 3D coverage is taken off first."""
    n = len(prints.frames)
    row = {f: i for i, f in enumerate(prints.frames)}
    keys = sorted(row[f] for f in annotated if f in row)
    need = prints.need.data.copy()
    if not np.array_equal(prints.need.indices, prints.seen.indices):
        raise ValueError("need and seen must share their sparsity pattern")
    for k in keys:
        if not known_need:
            lo, hi = bounds([x for x in keys if x != k], k, n)
            _cover(prints, need, k, lo, hi)
        need[prints.seen.indptr[k] : prints.seen.indptr[k + 1]] = 0.0
    total_pixels = float(prints.seen.sum()) or 1.0
    # best candidate of each interval between keyframes: lo -> (gain, row, hi)
    best: dict[int, tuple[float, int, int]] = {}

    def score(lo: int, hi: int) -> None:
        best.pop(lo, None)
        if hi - lo <= 0:
            return
        gains = _interval_gains(prints, need, lo, hi)
        at = int(np.argmax(gains))
        if gains[at] > 0:
            best[lo] = (float(gains[at]), lo + at, hi)

    edges = [-1, *keys, n]
    for a, b in zip(edges[:-1], edges[1:]):
        score(a + 1, b)
    picks = []
    while len(picks) < budget and best:
        lo = max(best, key=lambda s: (best[s][0], -best[s][1]))
        gain, k, hi = best[lo]
        _cover(prints, need, k, lo, hi)
        bisect.insort(keys, k)
        score(lo, k)
        score(k + 1, hi)
        picks.append(Pick(prints.frames[k], gain * prints.stride, gain / total_pixels))
    return picks

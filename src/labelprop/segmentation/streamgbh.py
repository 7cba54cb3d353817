"""Streaming hierarchical graph-based video segmentation, the baseline of paper 2's Table 1
(in the spirit of StreamGBH: Xu, Xiong and Corso, ECCV 2012, LIBSVX).

The video is cut into windows of `window` frames. Level 0 over-segments each frame with
Felzenszwalb-Huttenlocher; level L merges level L-1's regions on a space-time region graph
(spatial adjacency in a frame, pixel overlap between consecutive frames, chi-squared distance
of Lab histograms; colour only, no motion) with the FH criterion at a threshold growing with L.
The previous window's segments at each level are carried forward as fixed anchor nodes linked
to the window's first frame, so ids persist across windows (StreamGBH's Markov assumption).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import cv2
import numpy as np
from tqdm import tqdm

from labelprop.config.segmentation import StreamGBHConfig
from labelprop.segmentation.graph_segments import segment_frame
from labelprop.segmentation.region_graph import adjacency_pairs, chi_squared, fh_merge, normalise, overlap_pairs
from labelprop.segmentation.segment_files import SegmentedSequence, origin_from_labels


def lab_codes(color: np.ndarray, bins: int) -> np.ndarray:
    """(H, W, 3) RGB -> (H, W, 3) histogram bin of each Lab channel, offset by channel * bins."""
    lab = cv2.cvtColor(color, cv2.COLOR_RGB2LAB)
    return (lab.astype(np.int64) * bins // 256) + np.arange(3) * bins


def region_histograms(regions: np.ndarray, codes: np.ndarray, n: int, bins: int) -> np.ndarray:
    """(n, 3 * bins) Lab histogram counts of each region of a frame."""
    keys = (regions.reshape(-1, 1).astype(np.int64) * (3 * bins) + codes.reshape(-1, 3)).reshape(-1)
    return np.bincount(keys, minlength=n * 3 * bins).reshape(n, 3 * bins)


def group_sum(values: np.ndarray, groups: np.ndarray, n: int) -> np.ndarray:
    out = np.zeros((n,) + values.shape[1:], dtype=values.dtype)
    np.add.at(out, groups, values)
    return out


@dataclass
class _Window:
    regions: list[np.ndarray]  # level-0 region map per frame (window-global region index)
    histograms: np.ndarray  # (n, 3 * bins) per level-0 region
    sizes: np.ndarray  # (n,) pixels
    edges: np.ndarray  # (e, 2) spatial and temporal level-0 region pairs
    first: np.ndarray  # level-0 region map of the first frame


@dataclass
class StreamGBH:
    """Feed frames in order with `add`; `finish` returns every level's segment ids."""

    params: StreamGBHConfig
    shape: tuple[int, int]
    level0: list[np.ndarray] = field(default_factory=list)  # per frame (H, W) int32 local regions
    lookups: list[list[np.ndarray]] = field(default_factory=list)  # [level][frame] id per local region
    _pending: list = field(default_factory=list)
    _anchors: list = field(default_factory=list)  # per level: (ids map of the last frame, histograms by id)
    _next_id: list = field(default_factory=list)

    def __post_init__(self):
        levels = self.params.levels
        self.lookups = [[] for _ in range(levels)]
        self._anchors = [None] * levels
        self._next_id = [1] * levels

    def add(self, color: np.ndarray) -> None:
        p = self.params
        regions = segment_frame(color, p.base_scale, 0.8, p.base_min_size)
        codes = lab_codes(color, p.histogram_bins)
        n = int(regions.max()) + 1
        self._pending.append((regions, region_histograms(regions, codes, n, p.histogram_bins)))
        if len(self._pending) == p.window:
            self._flush()

    def finish(self) -> None:
        if self._pending:
            self._flush()

    def _window(self) -> _Window:
        maps, hists, edges, offset, previous = [], [], [], 0, None
        for regions, hist in self._pending:
            shifted = regions + offset
            maps.append(shifted)
            hists.append(hist)
            edges.append(adjacency_pairs(shifted))
            if previous is not None:
                edges.append(overlap_pairs(previous, shifted))
            previous = shifted
            offset += len(hist)
        histograms = np.concatenate(hists)
        sizes = histograms[:, : self.params.histogram_bins].sum(axis=1)
        return _Window(maps, histograms, sizes, np.concatenate(edges), maps[0])

    def _flush(self) -> None:
        p = self.params
        win = self._window()
        area = self.shape[0] * self.shape[1] / 100.0  # sizes in percent of a frame
        node_of_base = np.arange(len(win.sizes))
        for level in range(p.levels):
            n = int(node_of_base.max()) + 1
            hist = group_sum(win.histograms, node_of_base, n)
            sizes = group_sum(win.sizes.astype(float), node_of_base, n)
            edges = np.unique(node_of_base[win.edges], axis=0)
            edges = edges[edges[:, 0] != edges[:, 1]]
            anchor_ids = np.zeros(0, dtype=np.int64)
            anchor = self._anchors[level]
            if anchor is not None:
                anchor_map, anchor_hist_by_id = anchor
                anchor_ids = np.unique(anchor_map)
                position = np.searchsorted(anchor_ids, anchor_map)
                pairs = overlap_pairs(position + n, node_of_base[win.first])
                edges = np.concatenate([edges, pairs])
                hist = np.concatenate([hist, anchor_hist_by_id[anchor_ids]])
                sizes = np.concatenate([sizes, np.bincount(position.reshape(-1)).astype(float)])
            total = n + len(anchor_ids)
            flags = np.zeros(total, dtype=bool)
            flags[n:] = True
            normal = normalise(hist)
            weights = chi_squared(normal[edges[:, 0]], normal[edges[:, 1]]) if len(edges) else np.zeros(0)
            tau = p.level_scale * p.level_growth**level
            roots = fh_merge(total, edges, weights, sizes / area, tau, flags)
            # a component keeps its anchor's id, otherwise gets a new one
            root_id = {}
            for node in range(n, total):
                root_id[roots[node]] = int(anchor_ids[node - n])
            component, compact = np.unique(roots[:n], return_inverse=True)
            ids = np.empty(len(component), dtype=np.int64)
            for k, root in enumerate(component.tolist()):
                if root in root_id:
                    ids[k] = root_id[root]
                else:
                    ids[k] = self._next_id[level]
                    self._next_id[level] += 1
            base_ids = ids[compact[node_of_base]]
            self._store_level(level, win, base_ids)
            node_of_base = compact[node_of_base]
        self.level0.extend((m - m.min()).astype(np.int32) for m in win.regions)
        self._pending = []

    def _store_level(self, level: int, win: _Window, base_ids: np.ndarray) -> None:
        for regions in win.regions:
            low, high = int(regions.min()), int(regions.max())
            self.lookups[level].append(base_ids[low : high + 1].astype(np.uint32))
        last = win.regions[-1]
        low, high = int(last.min()), int(last.max())
        by_id = group_sum(win.histograms[low : high + 1], base_ids[low : high + 1], int(base_ids.max()) + 1)
        self._anchors[level] = (base_ids[last], by_id)

    def labels(self, level: int) -> np.ndarray:
        return np.stack([lookup[regions] for lookup, regions in zip(self.lookups[level], self.level0)])

    def segments_per_frame(self, level: int) -> float:
        return float(
            np.mean(
                [
                    len(np.unique(lookup[np.unique(regions)]))
                    for lookup, regions in zip(self.lookups[level], self.level0)
                ]
            )
        )

    def segments_total(self, level: int) -> int:
        """Distinct ids of a level over the whole video: its number of supervoxels."""
        return len(np.unique(np.concatenate(self.lookups[level])))


def _closest(counts: list[float], target: float) -> int:
    return int(np.argmin([abs(c - target) for c in counts]))


def choose_level(segmenter: StreamGBH, target: float | None, level: int = -1) -> int:
    """The configured level, or the one whose mean segments per frame is closest to `target`."""
    if level >= 0:
        return min(level, segmenter.params.levels - 1)
    return _closest([segmenter.segments_per_frame(k) for k in range(segmenter.params.levels)], target)


def choose_level_total(segmenter: StreamGBH, target_total: int) -> int:
    """The level whose total number of supervoxels over the video is closest to `target_total`:
    matching segments per frame alone lets a method that renames segments often look coarse."""
    return _closest([segmenter.segments_total(k) for k in range(segmenter.params.levels)], target_total)


def run_streamgbh(store, params: StreamGBHConfig, progress: bool = True) -> StreamGBH:
    """StreamGBH over a FrameStore's colour frames, every level kept."""
    width, height = store.size
    segmenter = StreamGBH(params, (height, width))
    for frame_id in tqdm(store.frame_ids, desc=f"streamgbh {store.name}", disable=not progress):
        segmenter.add(store.color(frame_id))
    segmenter.finish()
    return segmenter


def level_sequence(store, segmenter: StreamGBH, level: int, method: str = "streamgbh") -> SegmentedSequence:
    labels = segmenter.labels(level)
    return SegmentedSequence(method, list(store.frame_ids), labels, origin_from_labels(labels))


def streamgbh_sequences(
    store,
    params: StreamGBHConfig,
    target_segments: float | None = None,
    target_total: int | None = None,
    progress: bool = True,
) -> tuple[dict[str, SegmentedSequence], dict]:
    """StreamGBH at the level matched on segments per frame ("streamgbh") and, given
    `target_total`, at the level matched on total supervoxels ("streamgbh_total"); and a summary."""
    if params.level < 0 and target_segments is None:
        raise ValueError(
            "segmentation.streamgbh.level = -1 needs the consistent segmentation's segment count as target"
        )
    segmenter = run_streamgbh(store, params, progress)
    levels = range(params.levels)
    level = choose_level(segmenter, target_segments, params.level)
    sequences = {"streamgbh": level_sequence(store, segmenter, level)}
    summary = {
        "level": level,
        "target_segments_per_frame": target_segments,
        "segments_per_frame_by_level": [segmenter.segments_per_frame(k) for k in levels],
        "segments_total_by_level": [segmenter.segments_total(k) for k in levels],
    }
    if target_total is not None:
        summary["total_level"] = choose_level_total(segmenter, target_total)
        summary["target_segments_total"] = target_total
        sequences["streamgbh_total"] = level_sequence(store, segmenter, summary["total_level"], "streamgbh_total")
    return sequences, summary


def streamgbh_sequence(
    store, params: StreamGBHConfig, target_segments: float | None = None, progress: bool = True
) -> tuple[SegmentedSequence, dict]:
    """StreamGBH over a FrameStore's colour frames; returns the chosen level and a summary."""
    sequences, summary = streamgbh_sequences(store, params, target_segments, progress=progress)
    return sequences["streamgbh"], summary

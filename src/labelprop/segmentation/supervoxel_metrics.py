"""Space-time segmentation metrics of Xu & Corso's supervoxel benchmark (paper 2, section 5.2).

Volumes are (N, H, W) label arrays: a segment (or ground-truth segment) is every voxel with
one id over the whole video for the 3D metrics, and every pixel with one id in one frame for
the 2D metrics (computed per frame, then averaged over frames).

  undersegmentation error  UE(g) = (sum of Vol(s) over s meeting g - Vol(g)) / Vol(g)   (eq. 8)
  segmentation accuracy    ACCU(g) = sum of Vol(s ∩ g) over s with most of their volume in g, / Vol(g)   (eq. 9)
  boundary recall          fraction of ground-truth boundary voxels within `tolerance` pixels
                           of a segment boundary; 2D: within-frame boundaries, 3D: within-frame
                           and between-frame boundaries
  explained variation      sum_i (mu_seg(i) - mu)^2 / sum_i (x_i - mu)^2 over voxel colours (eq. 10)
UE and ACCU are averaged over ground-truth segments of at least `min_gt_size` voxels (2D: in
the frame, 3D: over the video): a sliver of a few pixels touching one large segment would
otherwise dominate the mean UE. Smaller ground-truth segments still occupy their voxels.
UE also has a median over the same ground-truth segments (2D: per frame, averaged over frames).
"""

from __future__ import annotations

import numpy as np

from labelprop.segmentation.graph_segments import relabel_compact


def _indices(labels: np.ndarray, compact: bool) -> np.ndarray:
    """Labels as indices 0..n-1; `compact` = they already are non-negative indices (evaluate
    renumbers a video once for all its metrics instead of once per metric)."""
    return labels if compact else relabel_compact(labels)[0]


def contingency(
    gt: np.ndarray, seg: np.ndarray, compact: bool = False
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int, int]:
    """Non-empty cells of the overlap table: (g index, s index, voxel count, n_g, n_s)."""
    g, s = _indices(gt, compact), _indices(seg, compact)
    n_g, n_s = int(g.max()) + 1, int(s.max()) + 1
    keys = g.reshape(-1).astype(np.int64) * n_s + s.reshape(-1)
    if n_g * n_s <= 4 * keys.size:  # a dense table is cheaper to count than to sort
        table = np.bincount(keys, minlength=n_g * n_s)
        keys = np.flatnonzero(table)
        counts = table[keys]
    else:
        keys, counts = np.unique(keys, return_counts=True)
    return keys // n_s, keys % n_s, counts, n_g, n_s


def per_segment_ue_accuracy(
    gt: np.ndarray, seg: np.ndarray, min_gt_size: int = 0, compact: bool = False
) -> tuple[np.ndarray, np.ndarray]:
    """(UE, ACCU) of every ground-truth segment of at least `min_gt_size` voxels (and present)."""
    g, s, counts, n_g, n_s = contingency(gt, seg, compact)
    vol_g = np.bincount(g, weights=counts, minlength=n_g)
    vol_s = np.bincount(s, weights=counts, minlength=n_s)
    counted = (vol_g > 0) & (vol_g >= min_gt_size)
    met = np.bincount(g, weights=vol_s[s], minlength=n_g)[counted]
    inside = 2 * counts > vol_s[s]  # most of s lies in g
    covered = np.bincount(g[inside], weights=counts[inside], minlength=n_g)[counted]
    return (met - vol_g[counted]) / vol_g[counted], covered / vol_g[counted]


def _summary(gt: np.ndarray, seg: np.ndarray, min_gt_size: int, compact: bool) -> tuple[float, float, float]:
    """(mean UE, median UE, mean ACCU) over ground-truth segments: the median is reported beside
    the mean because one large object meeting many segments can dominate the mean UE."""
    ue, accuracy = per_segment_ue_accuracy(gt, seg, min_gt_size, compact)
    if not len(ue):
        return float("nan"), float("nan"), float("nan")
    return float(ue.mean()), float(np.median(ue)), float(accuracy.mean())


def ue_accuracy_3d(
    gt: np.ndarray, seg: np.ndarray, min_gt_size: int = 0, compact: bool = False
) -> tuple[float, float, float]:
    """(3D UE mean, 3D UE median, 3D accuracy) over space-time volumes."""
    return _summary(gt, seg, min_gt_size, compact)


def ue_accuracy_2d(
    gt: np.ndarray, seg: np.ndarray, min_gt_size: int = 0, compact: bool = False
) -> tuple[float, float, float]:
    """(2D UE mean, 2D UE median, 2D accuracy): each frame on its own, then averaged over frames."""
    values = np.array([_summary(g, s, min_gt_size, compact) for g, s in zip(gt, seg)])
    return tuple(float(v) for v in np.nanmean(values, axis=0))


def undersegmentation_accuracy_3d(gt: np.ndarray, seg: np.ndarray, min_gt_size: int = 0) -> tuple[float, float]:
    """(3D UE, 3D accuracy) over space-time volumes."""
    ue, _, accuracy = ue_accuracy_3d(gt, seg, min_gt_size)
    return ue, accuracy


def undersegmentation_accuracy_2d(gt: np.ndarray, seg: np.ndarray, min_gt_size: int = 0) -> tuple[float, float]:
    """(2D UE, 2D accuracy): each frame on its own, averaged over frames."""
    ue, _, accuracy = ue_accuracy_2d(gt, seg, min_gt_size)
    return ue, accuracy


def boundaries(volume: np.ndarray, temporal: bool) -> np.ndarray:
    """Voxels whose label differs from the next voxel along x or y (and t when `temporal`)."""
    edge = np.zeros(volume.shape, dtype=bool)
    edge[:, :, :-1] |= volume[:, :, :-1] != volume[:, :, 1:]
    edge[:, :-1, :] |= volume[:, :-1, :] != volume[:, 1:, :]
    if temporal:
        edge[:-1] |= volume[:-1] != volume[1:]
    return edge


def boundary_recall(gt: np.ndarray, seg: np.ndarray, temporal: bool, tolerance: int) -> float:
    """Fraction of ground-truth boundary voxels with a segment boundary within `tolerance`
    pixels in the same frame (1.0 when the ground truth has no boundary)."""
    truth = boundaries(gt, temporal)
    if not truth.any():
        return 1.0
    found = boundaries(seg, temporal)
    if tolerance > 0:
        from scipy import ndimage  # here: planning the workflow imports this module, not SciPy

        found = ndimage.binary_dilation(found, structure=np.ones((1, 2 * tolerance + 1, 2 * tolerance + 1), dtype=bool))
    return float((truth & found).sum() / truth.sum())


def explained_variation(seg: np.ndarray, values: np.ndarray, compact: bool = False) -> float:
    """R^2 of replacing each voxel's value (e.g. RGB, (N, H, W, C)) by its supervoxel's mean.

    Both sums of squares come from per-segment sums (sum n_s mean_s^2 - n mu^2 and
    sum x^2 - n mu^2), so no float copy of the video is made."""
    flat_s = _indices(seg, compact).reshape(-1)
    x = values.reshape(flat_s.size, -1)
    n = np.bincount(flat_s).astype(np.float64)
    explained = total = 0.0
    for c in range(x.shape[1]):
        channel = x[:, c]
        sums = np.bincount(flat_s, weights=channel)
        squares = float(np.square(channel, dtype=np.float64).sum())
        offset = sums.sum() ** 2 / flat_s.size
        explained += float((sums**2 / n).sum()) - offset
        total += squares - offset
    return float(explained / total) if total > 0 else 1.0


METRICS = [
    "ue_2d",
    "ue_2d_median",
    "ue_3d",
    "ue_3d_median",
    "accuracy_2d",
    "accuracy_3d",
    "boundary_2d",
    "boundary_3d",
    "explained_variation",
]


def evaluate(
    gt: np.ndarray, seg: np.ndarray, color: np.ndarray, tolerance: int, min_gt_size: int = 0
) -> dict[str, float]:
    """Every Table 1 metric of segmentation `seg` against ground-truth segments `gt` (N, H, W)."""
    if gt.shape != seg.shape or color.shape[:3] != gt.shape:
        raise ValueError(f"shapes differ: gt {gt.shape}, segments {seg.shape}, colour {color.shape}")
    g, s = relabel_compact(gt)[0], relabel_compact(seg)[0]
    ue_2d, ue_2d_median, acc_2d = ue_accuracy_2d(g, s, min_gt_size, compact=True)
    ue_3d, ue_3d_median, acc_3d = ue_accuracy_3d(g, s, min_gt_size, compact=True)
    return {
        "ue_2d": ue_2d,
        "ue_2d_median": ue_2d_median,
        "ue_3d": ue_3d,
        "ue_3d_median": ue_3d_median,
        "accuracy_2d": acc_2d,
        "accuracy_3d": acc_3d,
        "boundary_2d": boundary_recall(gt, seg, temporal=False, tolerance=tolerance),
        "boundary_3d": boundary_recall(gt, seg, temporal=True, tolerance=tolerance),
        "explained_variation": explained_variation(s, color, compact=True),
    }

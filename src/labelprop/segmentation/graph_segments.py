"""Per-frame graph-based segmentation (Felzenszwalb & Huttenlocher 2004, paper 2's [5])."""

from __future__ import annotations

import numpy as np

from labelprop.config.segmentation import FelzenszwalbConfig

REFERENCE_AREA = 640 * 480  # min_size values in the config are given at this resolution


def scaled_min_size(min_size: int, shape: tuple[int, int]) -> int:
    """A minimum segment size given at 640x480, for an image of `shape` (same field of view)."""
    return max(1, int(round(min_size * shape[0] * shape[1] / REFERENCE_AREA)))


def segment_frame(color: np.ndarray, scale: float, sigma: float, min_size: int) -> np.ndarray:
    """(H, W, 3) uint8 RGB -> (H, W) int32 segment labels 0..n-1 (min_size at 640x480)."""
    from skimage.segmentation import felzenszwalb  # here: planning the workflow imports this module, not scikit-image

    labels = felzenszwalb(color, scale=scale, sigma=sigma, min_size=scaled_min_size(min_size, color.shape[:2]))
    return labels.astype(np.int32, copy=False)


def felzenszwalb_segments(color: np.ndarray, settings: FelzenszwalbConfig) -> np.ndarray:
    """Per-frame segments under segmentation.felzenszwalb (the baseline's, and the start of ours)."""
    return segment_frame(color, settings.scale, settings.sigma, settings.min_size)


def relabel_compact(labels: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Labels -> (labels renumbered 0..n-1 in order of value, the original value of each)."""
    flat = labels.reshape(-1)
    low, high = int(flat.min()), int(flat.max())
    if high - low > 4 * flat.size:  # sparse ids: sort
        values, inverse = np.unique(flat, return_inverse=True)
        return inverse.reshape(labels.shape).astype(np.int32), values
    shifted = flat.astype(np.int64) - low
    present = np.bincount(shifted, minlength=high - low + 1) > 0
    lookup = np.cumsum(present) - 1
    return lookup[shifted].reshape(labels.shape).astype(np.int32), (np.flatnonzero(present) + low).astype(labels.dtype)

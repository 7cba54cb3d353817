"""Colour over-segmentations from scikit-image: SLIC and Felzenszwalb-Huttenlocher graph-based."""

from __future__ import annotations

import warnings

import numpy as np
import pandas as pd
from skimage.segmentation import felzenszwalb, slic

from labelprop.config.superpixels import FelzenszwalbConfig, SlicConfig


def relabel(segments: np.ndarray) -> np.ndarray:
    """Consecutive ids 0..n-1 (int32), in order of first appearance in raster order.

    pandas.unique hashes and keeps the order of appearance: linear time, where np.unique sorts
    every pixel (a third of the planes method's time went to such sorts)."""
    flat = segments.ravel()
    first = pd.unique(flat)
    lookup = np.empty(int(first.max()) - int(first.min()) + 1, dtype=np.int32)
    lookup[first - first.min()] = np.arange(len(first), dtype=np.int32)
    return lookup[flat - first.min()].reshape(segments.shape)


def slic_segments(image: np.ndarray, params: SlicConfig, scale: float = 1.0) -> np.ndarray:
    """SLIC on an (H, W, C) image (RGB uint8 is converted to Lab; other inputs are used as given)."""
    n = max(2, int(round(params.n_segments * scale * scale)))
    rgb = image.dtype == np.uint8 and image.shape[-1] == 3
    out = slic(
        image,
        n_segments=n,
        compactness=params.compactness,
        sigma=params.sigma,
        start_label=0,
        channel_axis=-1,
        convert2lab=rgb,
        enforce_connectivity=True,
    )
    return relabel(out)


def felzenszwalb_segments(image: np.ndarray, params: FelzenszwalbConfig, scale: float = 1.0) -> np.ndarray:
    """Graph-based segmentation; channels (uint8 RGB or floats ~[0, 1]) enter one joint Euclidean distance."""
    min_size = max(1, int(round(params.min_size * scale * scale)))
    with warnings.catch_warnings():  # a plane channel makes 4 channels, which is intended
        warnings.simplefilter("ignore", RuntimeWarning)
        out = felzenszwalb(image, scale=params.scale, sigma=params.sigma, min_size=min_size, channel_axis=-1)
    return relabel(out)

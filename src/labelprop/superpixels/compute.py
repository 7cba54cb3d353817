"""Superpixels of one frame by any of METHODS, at the configured working scale."""

from __future__ import annotations

from typing import Mapping

import cv2
import numpy as np

from labelprop.config.structured import structured
from labelprop.config.superpixels import SuperpixelsConfig
from labelprop.geometry import Intrinsics
from labelprop.superpixels.image import felzenszwalb_segments, relabel, slic_segments
from labelprop.superpixels.planes import plane_superpixels

METHODS = ("slic", "felzenszwalb", "planes")


def compute_superpixels(
    color: np.ndarray, depth_m: np.ndarray, intr: Intrinsics, params: SuperpixelsConfig | Mapping, seed: int = 0
) -> np.ndarray:
    """(H, W) int32 superpixel ids 0..n-1 of one RGB-D frame; `params` is the superpixels group
    (its composed dict is accepted too, for callers holding the plain config)."""
    params = structured(SuperpixelsConfig, params, "superpixels")
    method = params.method
    scale = float(params.work_scale)
    if method == "planes":
        segments, _ = plane_superpixels(color, depth_m, intr, params, scale, seed)
        return segments
    height, width = color.shape[:2]
    work = (
        color
        if scale == 1.0
        else cv2.resize(
            color, (max(1, round(width * scale)), max(1, round(height * scale))), interpolation=cv2.INTER_AREA
        )
    )
    if method == "slic":
        segments = slic_segments(work, params.slic, scale)
    elif method == "felzenszwalb":
        segments = felzenszwalb_segments(work, params.felzenszwalb, scale)
    else:
        raise ValueError(f"superpixels.method must be one of {METHODS}, found {method!r}")
    if scale != 1.0:
        segments = relabel(cv2.resize(segments, (width, height), interpolation=cv2.INTER_NEAREST))
    return segments

"""Fill a keyframe's depth holes before its labels are projected (projection_refined).

Windows and screens return no depth on a Kinect, nor do dark or glossy patches, so their
annotated labels never reach another frame: on the default scenes most of the refined method's
remaining error was such regions. Their surroundings usually lie on the same surface, so the
holes are filled by Telea inpainting from the measured depth around them (on a 1/`scale` image
for speed, a few milliseconds per keyframe), and the filled points vote like measured ones.
"""

from __future__ import annotations

import cv2
import numpy as np


def fill_depth_holes(depth_m: np.ndarray, scale: int = 4, radius: int = 3) -> np.ndarray:
    """(H, W) float32 depth with every 0 replaced by inpainted depth; measured pixels unchanged.
    A frame without any measured depth is returned as it is."""
    depth_m = np.asarray(depth_m, dtype=np.float32)
    holes = depth_m <= 0
    if not holes.any() or holes.all():
        return depth_m.copy()
    height, width = depth_m.shape
    size = (max(1, width // scale), max(1, height // scale))
    # in millimetres as uint16: OpenCV's Telea inpainting of float32 images returns noise
    small = (
        np.round(cv2.resize(depth_m, size, interpolation=cv2.INTER_NEAREST) * 1000.0).clip(0, 65535).astype(np.uint16)
    )
    filled = cv2.inpaint(small, (small == 0).astype(np.uint8), radius, cv2.INPAINT_TELEA).astype(np.float32) / 1000.0
    full = cv2.resize(filled, (width, height), interpolation=cv2.INTER_LINEAR)
    return np.where(holes, np.maximum(full, 0.0), depth_m).astype(np.float32)

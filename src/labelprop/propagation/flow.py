"""Dense optical flow from frame k to frame k-1 for the optical-flow baseline (paper 1, IV-A).

Paper 1 used LDOF (MATLAB). OpenCV's DIS (Kroeger et al. 2016, coarse-to-fine patch
inverse search + variational refinement) and Farneback (polynomial expansion) stand in;
TV-L1 lives in opencv-contrib (`cv2.optflow`), which opencv-python-headless does not ship.
"""

from __future__ import annotations

import cv2
import numpy as np

from labelprop.config.propagation import OpticalFlowConfig

FLOWS = ("dis", "farneback")
DIS_PRESETS = {
    "ultrafast": cv2.DISOPTICAL_FLOW_PRESET_ULTRAFAST,
    "fast": cv2.DISOPTICAL_FLOW_PRESET_FAST,
    "medium": cv2.DISOPTICAL_FLOW_PRESET_MEDIUM,
}


def check_flow_params(flow: OpticalFlowConfig) -> None:
    """ValueError naming the key when the flow method or DIS preset is unknown (before any work)."""
    if flow.flow not in FLOWS:
        raise ValueError(f"optical_flow.flow must be one of {FLOWS}, found {flow.flow!r}")
    if flow.dis_preset not in DIS_PRESETS:
        raise ValueError(f"optical_flow.dis_preset must be one of {tuple(DIS_PRESETS)}, found {flow.dis_preset!r}")


def to_gray(rgb: np.ndarray) -> np.ndarray:
    return cv2.cvtColor(np.ascontiguousarray(rgb), cv2.COLOR_RGB2GRAY)


def dense_flow(current: np.ndarray, previous: np.ndarray, flow: OpticalFlowConfig) -> np.ndarray:
    """(H, W, 2) float32 flow: pixel (x, y) of `current` sits at (x + u, y + v) in `previous`.

    current, previous: (H, W) uint8 grey images; flow: the optical_flow group.
    """
    check_flow_params(flow)
    if flow.flow == "dis":
        dis = cv2.DISOpticalFlow_create(DIS_PRESETS[flow.dis_preset])
        return dis.calc(current, previous, None)
    fb = flow.farneback
    return cv2.calcOpticalFlowFarneback(
        current, previous, None, fb.pyr_scale, fb.levels, fb.winsize, fb.iterations, fb.poly_n, fb.poly_sigma, 0
    )


def flow_targets(flow: np.ndarray) -> np.ndarray:
    """Flat index of the pixel of frame k-1 that each pixel of frame k flows to (rounded), -1 outside."""
    height, width = flow.shape[:2]
    u = np.rint(np.arange(width, dtype=np.float32)[None, :] + flow[..., 0]).astype(np.int64)
    v = np.rint(np.arange(height, dtype=np.float32)[:, None] + flow[..., 1]).astype(np.int64)
    inside = (u >= 0) & (u < width) & (v >= 0) & (v < height)
    return np.where(inside, v * width + u, -1).ravel()

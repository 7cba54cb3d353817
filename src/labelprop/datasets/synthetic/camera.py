"""Colour-camera effects of a hand-held consumer RGB-D sensor after the image is lit.

The lens blurs by a small Gaussian point-spread function; motion blur smears the image along
the camera's own motion during the exposure (one global direction and length a frame:
hand-held blur is dominated by rotation, which moves every pixel about alike); auto white
balance drifts each channel's gain slowly; recordings are JPEG-compressed. Each effect is a
pure function of the image and a few numbers, so each has a known answer.
"""

from __future__ import annotations

import cv2
import numpy as np

BLUR_SUBSAMPLES = 8
"""Samples per pixel of blur length when drawing the motion kernel (anti-aliasing)."""


def image_motion_px(
    intrinsics: tuple[float, float, float, float], start_pose: np.ndarray, end_pose: np.ndarray, depth_m: float
) -> np.ndarray:
    """(dx, dy) pixels the image centre moves between two camera-to-world poses, for a
    surface `depth_m` in front of the camera at the start."""
    fx, fy = intrinsics[0], intrinsics[1]
    point = start_pose[:3, :3] @ np.array([0.0, 0.0, depth_m]) + start_pose[:3, 3]
    in_end = end_pose[:3, :3].T @ (point - end_pose[:3, 3])
    if in_end[2] <= 1e-6:
        return np.zeros(2)
    # the centre pixel starts on the optical axis, so its displacement is the projection itself
    return np.array([fx * in_end[0] / in_end[2], fy * in_end[1] / in_end[2]])


def motion_blur_kernel(motion_px: np.ndarray) -> np.ndarray | None:
    """Normalised line kernel along `motion_px` (a box filter of the motion's length in its
    direction), cropped to its support; None when the motion is under half a pixel."""
    length = float(np.hypot(*motion_px))
    if length < 0.5:
        return None
    half = int(np.ceil(length / 2)) + 1
    kernel = np.zeros((2 * half + 1, 2 * half + 1), np.float32)
    n = max(2, int(np.ceil(length * BLUR_SUBSAMPLES)))
    steps = (np.arange(n) + 0.5) / n - 0.5
    xs = half + steps * motion_px[0]
    ys = half + steps * motion_px[1]
    # bilinear splat of every sample, so a sub-pixel length still sums to one
    x0, y0 = np.floor(xs).astype(int), np.floor(ys).astype(int)
    fx, fy = xs - x0, ys - y0
    for dx, dy, w in ((0, 0, (1 - fx) * (1 - fy)), (1, 0, fx * (1 - fy)), (0, 1, (1 - fx) * fy), (1, 1, fx * fy)):
        np.add.at(kernel, (y0 + dy, x0 + dx), w.astype(np.float32))
    # crop to the support, keeping the kernel centred (filter2D anchors at the middle)
    rows, cols = np.flatnonzero(kernel.sum(1) > 1e-7), np.flatnonzero(kernel.sum(0) > 1e-7)
    reach_y = max(half - rows[0], rows[-1] - half)
    reach_x = max(half - cols[0], cols[-1] - half)
    kernel = kernel[half - reach_y : half + reach_y + 1, half - reach_x : half + reach_x + 1]
    return kernel / kernel.sum()


def blur(image: np.ndarray, motion_px: np.ndarray, lens_blur_px: float = 0.0) -> np.ndarray:
    """(H, W, 3) float32 image through the lens's Gaussian of std `lens_blur_px` and smeared
    along `motion_px` (replicated borders); the two filters commute."""
    if lens_blur_px > 0:
        image = cv2.GaussianBlur(image, (0, 0), lens_blur_px, borderType=cv2.BORDER_REPLICATE)
    kernel = motion_blur_kernel(motion_px)
    if kernel is None:
        return image
    return cv2.filter2D(image, -1, kernel, borderType=cv2.BORDER_REPLICATE)


def jpeg_roundtrip(rgb: np.ndarray, quality: int) -> np.ndarray:
    """(H, W, 3) uint8 image after JPEG compression at `quality` (1-100); 0 leaves it as is."""
    if quality <= 0:
        return rgb
    # cvtColor swaps the channels in one vectorised pass; a reversed numpy view is copied slowly
    ok, encoded = cv2.imencode(".jpg", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_JPEG_QUALITY, int(quality)])
    if not ok:
        raise RuntimeError("JPEG encoding failed")
    return cv2.cvtColor(cv2.imdecode(encoded, cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB)

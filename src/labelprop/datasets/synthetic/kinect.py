"""Kinect-like depth measurement: what a structured-light sensor reports for a true z-depth.

Axial noise grows with the square of distance (Nguyen, Izadi and Lovell 2012, "Modeling
Kinect sensor noise for improved 3D reconstruction and tracking") and is spatially
correlated, since depth comes from block matching of the projected pattern; a Kinect v1
reports disparity in 1/8-pixel steps, so depth comes in steps that grow as z^2 (Khoshelham and
Elberink 2012). Surfaces out of range, seen at grazing angles, just behind a depth edge
(where the projector's pattern is shadowed: either a random band or the projector's true
shadow, computed from the baseline), at the right border, made of glass or black screens, dark enough to
absorb the pattern, or glossy and seen head-on give no reading, written 0. Finally the depth
image is resampled into the depth camera, which is shifted against the colour camera by a
few pixels and captures a little later.
"""

from __future__ import annotations

import cv2
import numpy as np
from scipy.special import ndtri

from labelprop.datasets.synthetic.noise import STANDARD_NORMAL
from labelprop.datasets.synthetic.settings import SyntheticSettings

EDGE_JUMP = 0.05
"""A neighbour nearer by more than this fraction of the depth marks a depth edge."""
DISPARITY_BASELINE_M = 0.075
"""Kinect v1 projector-camera baseline."""
DISPARITY_FOCAL_PX = 580.0
"""Kinect v1 IR camera focal length at 640x480."""
DISPARITY_SUBPIXEL = 8
"""Disparity is reported in 1/8 pixel."""
INTERPOLATION_STD = 2.0 / 3.0
"""Std of unit white noise after bilinear upsampling (2/3 per axis squared, square-rooted)."""


def axial_noise_std(z: np.ndarray) -> np.ndarray:
    """Std of the depth error in metres at z-depth z metres (Nguyen et al. 2012, Eq. 3)."""
    return 0.0012 + 0.0019 * (z - 0.4) ** 2


def behind_depth_edge(z: np.ndarray) -> np.ndarray:
    """Pixels with a 4-neighbour nearer than them by more than EDGE_JUMP * z."""
    edge = np.zeros(z.shape, dtype=bool)
    threshold = EDGE_JUMP * z
    down = z[1:, :] - z[:-1, :]
    edge[1:, :] |= down > threshold[1:, :]
    edge[:-1, :] |= -down > threshold[:-1, :]
    right = z[:, 1:] - z[:, :-1]
    edge[:, 1:] |= right > threshold[:, 1:]
    edge[:, :-1] |= -right > threshold[:, :-1]
    return edge


def projector_shadow(z: np.ndarray, settings: SyntheticSettings) -> np.ndarray:
    """(H, W) bool: pixels the projector's light does not reach. With the projector on the
    camera's right, a pixel u of disparity d(u) = f b / z(u) is lit through projector column
    p(u) = u - d(u); it is in shadow when a pixel to its right maps to a projector column left
    of it, i.e. p(u) > min over u' > u of p(u') (a nearer surface took that projector ray)."""
    focal = DISPARITY_FOCAL_PX * settings.width / 640.0
    projector = np.arange(z.shape[1], dtype=np.float32)[None, :] - np.float32(focal * DISPARITY_BASELINE_M) / z
    right_min = np.minimum.accumulate(projector[:, ::-1], axis=1)[:, ::-1]
    shadow = np.zeros(z.shape, dtype=bool)
    shadow[:, :-1] = projector[:, :-1] > right_min[:, 1:] + np.float32(0.5)
    return shadow


def disparity_step_constant(settings: SyntheticSettings) -> float:
    """c in z = c / d, d in 1/8-pixel disparity units of the sensor's native 640x480 image:
    a smaller image is a subsampled Kinect image, so its depth keeps the native steps."""
    return DISPARITY_SUBPIXEL * DISPARITY_FOCAL_PX * DISPARITY_BASELINE_M


def quantise_depth(z: np.ndarray, settings: SyntheticSettings) -> np.ndarray:
    """Depth rounded to the nearest depth a Kinect v1 can report (integer 1/8-px disparity)."""
    c = np.float32(disparity_step_constant(settings))
    disparity = np.rint(c / np.maximum(z, np.float32(1e-3)))
    return c / np.maximum(disparity, np.float32(1.0))


def correlated_noise(rng: np.random.Generator, shape: tuple[int, int], width_px: float) -> np.ndarray:
    """(H, W) float32 unit-variance noise whose values agree over about `width_px` pixels:
    white noise on a coarse grid, bilinearly upsampled and rescaled to unit std."""
    height, width = shape
    coarse = (int(np.ceil(height / width_px)) + 1, int(np.ceil(width / width_px)) + 1)
    grid = STANDARD_NORMAL.sample(rng, coarse[0] * coarse[1]).reshape(coarse)
    smooth = cv2.resize(grid, (width, height), interpolation=cv2.INTER_LINEAR)
    smooth *= np.float32(1.0 / INTERPOLATION_STD)
    return smooth


def depth_noise(z: np.ndarray, rng: np.random.Generator, settings: SyntheticSettings) -> np.ndarray:
    """(H, W) float32 axial noise in metres: half its variance per pixel, half correlated over
    `depth_noise_correlation_px` (all per pixel when that is 0)."""
    white = STANDARD_NORMAL.sample(rng, z.size).reshape(z.shape)
    if settings.depth_noise_correlation_px > 0:
        white += correlated_noise(rng, z.shape, settings.pixels(settings.depth_noise_correlation_px))
        white *= np.float32(np.sqrt(0.5))
    white *= (np.float32(settings.depth_noise_scale) * axial_noise_std(z)).astype(np.float32)
    return white


def dark_dropout_mask(luminance: np.ndarray, rng: np.random.Generator, settings: SyntheticSettings) -> np.ndarray:
    """Pixels whose surface is too dark to reflect the pattern: black drops with probability
    `dark_dropout`, falling linearly to 0 at albedo luminance `dark_albedo`. The draws are
    spatially correlated (thresholded smooth noise), so holes come in blobs, as block
    matching loses whole patches, not single pixels."""
    chance = np.clip(1.0 - luminance / np.float32(settings.dark_albedo), 0.0, 1.0) * np.float32(settings.dark_dropout)
    if settings.depth_noise_correlation_px > 0:
        field = correlated_noise(rng, luminance.shape, settings.pixels(settings.depth_noise_correlation_px))
        dark = chance > 0
        dropped = np.zeros(luminance.shape, dtype=bool)
        dropped[dark] = field[dark] < ndtri(np.minimum(chance[dark], np.float32(1 - 1e-6)))
        return dropped
    return rng.random(luminance.shape, dtype=np.float32) < chance


def measure_depth(
    z: np.ndarray,
    cos_incidence: np.ndarray,
    rng: np.random.Generator,
    settings: SyntheticSettings,
    no_return: np.ndarray | None = None,
    luminance: np.ndarray | None = None,
    glossy: np.ndarray | None = None,
) -> np.ndarray:
    """(H, W) uint16 depth in millimetres (0 = no reading) from true z-depth in metres, the
    |cosine| of the angle between viewing ray and surface normal, and optionally per-pixel
    masks of materials that return nothing (glass, screens) or are glossy, and the albedo
    luminance in [0, 1] (dark surfaces drop out). Still in the colour camera's pixels."""
    valid = (z >= settings.depth_min) & (z <= settings.depth_max) & (cos_incidence >= settings.grazing_cos)
    if settings.edge_dropout > 0:
        edge = behind_depth_edge(z)
        valid[edge] &= rng.random(int(edge.sum()), dtype=np.float32) >= settings.edge_dropout
    if settings.projector_shadow:
        valid &= ~projector_shadow(z, settings)
    invalid_columns = int(round(settings.pixels(settings.depth_invalid_columns)))
    if invalid_columns > 0:
        valid[:, z.shape[1] - invalid_columns :] = False
    if no_return is not None:
        valid &= ~no_return
    if glossy is not None and settings.specular_materials:
        valid &= ~(glossy & (cos_incidence > np.float32(np.cos(np.radians(settings.specular_deg)))))
    if luminance is not None and settings.dark_dropout > 0:
        valid &= ~dark_dropout_mask(luminance, rng, settings)
    measured = z
    if settings.depth_noise:
        measured = z + depth_noise(z, rng, settings)
    if settings.depth_quantisation:
        measured = quantise_depth(measured, settings)
    millimetres = np.clip(np.rint(measured * 1000), 1, np.iinfo(np.uint16).max).astype(np.uint16)
    millimetres[~valid] = 0
    return millimetres


def depth_camera_homography(
    intrinsics: tuple[float, float, float, float],
    color_rotation: np.ndarray,
    depth_rotation: np.ndarray,
    shift_px: tuple[float, float],
) -> np.ndarray:
    """3x3 map from a depth-camera pixel to the colour-camera pixel that sees the same
    direction: the rotation between the two capture instants (K R_c^T R_d K^-1; the
    camera's translation in a few milliseconds is a fraction of a millimetre and is
    neglected) and the fixed misregistration `shift_px` = (dx, dy), so a depth edge appears
    dx pixels to the right of the colour edge."""
    fx, fy, cx, cy = intrinsics
    k = np.array([[fx, 0.0, cx], [0.0, fy, cy], [0.0, 0.0, 1.0]])
    shift = np.array([[1.0, 0.0, -shift_px[0]], [0.0, 1.0, -shift_px[1]], [0.0, 0.0, 1.0]])
    return shift @ k @ color_rotation.T @ depth_rotation @ np.linalg.inv(k)


def into_depth_camera(depth_mm: np.ndarray, homography: np.ndarray) -> np.ndarray:
    """The colour-aligned depth image as the depth camera sees it: nearest-neighbour
    resampling (depth is never blended across an edge); pixels the colour camera does not
    cover read 0, as the invalid border of a registered Kinect image."""
    if np.allclose(homography, np.eye(3)):
        return depth_mm
    height, width = depth_mm.shape
    return cv2.warpPerspective(
        depth_mm,
        homography,
        (width, height),
        flags=cv2.INTER_NEAREST | cv2.WARP_INVERSE_MAP,
        borderMode=cv2.BORDER_CONSTANT,
        borderValue=0,
    )

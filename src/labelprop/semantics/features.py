"""Geometry and appearance features of the segments of one RGB-D frame (paper 2, 3.4), in the
spirit of Gupta et al.'s superpixel features: size and image position, depth statistics,
height above the floor, surface orientation relative to gravity, planarity, colour and texture.

Gravity: features are computed in the world frame of the poses, whose +z axis must point up
(the synthetic scenes' world frame: z up, floor at z = 0). The floor height is a parameter
(`floor_height`), estimated per sequence by `estimate_floor_height`.

All statistics are per-segment sums over pixels (np.bincount), so a frame costs a few dozen
vectorised passes over its pixels whatever the number of segments.
"""

from __future__ import annotations

import cv2
import numpy as np

from labelprop.config.mapping import MappingFeaturesConfig
from labelprop.geometry import Intrinsics, backproject, transform_points

FEATURE_GROUPS = (
    ("log_area_fraction", 1),
    ("valid_depth_fraction", 1),
    ("image_position", 4),
    ("depth", 4),
    ("height", 4),
    ("extent", 3),
    ("planarity", 2),
    ("plane_normal_up", 1),
    ("normal_up", 2),
    ("normal_up_histogram", 5),
    ("log_area_m2", 1),
    ("lab_mean", 3),
    ("lab_std", 3),
    ("lab_histogram", 15),
    ("gradient", 2),
    ("orientation_histogram", 6),
    ("laplacian", 1),
)
"""(name, width) of every feature group, in column order (docs/mapping.md explains each)."""

N_FEATURES = sum(width for _, width in FEATURE_GROUPS)
HIST_BINS = 5  # bins of the normal and colour-channel histograms
ORIENTATION_BINS = 6  # unsigned gradient orientation bins over [0, pi)


def feature_names() -> list[str]:
    return [f"{name}[{i}]" if width > 1 else name for name, width in FEATURE_GROUPS for i in range(width)]


def pixel_normals(points: np.ndarray, valid: np.ndarray, step: int) -> np.ndarray:
    """Unit normals (H, W, 3) of camera-frame points from central differences `step` pixels
    apart (a wider baseline than adjacent pixels averages out depth noise), oriented to face the
    camera; zero where a neighbour has no depth or near the border."""
    k = step
    dx = np.zeros_like(points)
    dy = np.zeros_like(points)
    dx[:, k:-k] = points[:, 2 * k :] - points[:, : -2 * k]
    dy[k:-k] = points[2 * k :] - points[: -2 * k]
    normal = np.cross(dx, dy)
    ok = np.zeros_like(valid)
    ok[k:-k, k:-k] = (
        valid[k:-k, k:-k] & valid[k:-k, 2 * k :] & valid[k:-k, : -2 * k] & valid[2 * k :, k:-k] & valid[: -2 * k, k:-k]
    )
    length = np.linalg.norm(normal, axis=-1)
    ok &= length > 0
    normal = np.where(ok[..., None], normal / np.maximum(length, 1e-12)[..., None], 0.0)
    facing = np.sum(normal * points, axis=-1) > 0  # pointing away from the camera: flip
    normal[facing] *= -1
    return normal.astype(np.float32)


def estimate_floor_height(heights: np.ndarray, percentile: float) -> float:
    """Floor height = a low percentile of the world z of the sequence's points (robust to the
    few depth outliers below the floor)."""
    heights = heights[np.isfinite(heights)]
    return float(np.percentile(heights, percentile)) if heights.size else 0.0


def camera_points(depth_m: np.ndarray, intr: Intrinsics, min_depth: float, max_depth: float):
    """(camera points (H, W, 3), valid (H, W)): depth outside [min, max] counts as missing."""
    valid = (depth_m >= min_depth) & (depth_m <= max_depth)
    return backproject(np.where(valid, depth_m, 0.0), intr), valid


def to_world(pose: np.ndarray, camera: np.ndarray) -> np.ndarray:
    """World points (H, W, 3) of camera points, with the pose in float32 as the features use it."""
    return transform_points(np.asarray(pose, dtype=np.float32), camera)


def world_points(depth_m: np.ndarray, intr: Intrinsics, pose: np.ndarray, min_depth: float, max_depth: float):
    """(camera points (H, W, 3), world points (H, W, 3), valid (H, W))."""
    camera, valid = camera_points(depth_m, intr, min_depth, max_depth)
    return camera, to_world(pose, camera), valid


def segment_features(
    color: np.ndarray,
    depth_m: np.ndarray,
    segments: np.ndarray,
    intr: Intrinsics,
    pose: np.ndarray,
    floor_height: float,
    params: MappingFeaturesConfig,
    camera_normals: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Features of every segment of a frame.

    color (H, W, 3) uint8 RGB, depth_m (H, W) metres (0 = missing), segments (H, W) integer ids,
    pose camera-to-world 4x4 with world z up; floor_height: the floor's world z (the sequence's, set
    or estimated); params: depth range and normal step; camera_normals: `pixel_normals` of this frame
    if the caller already has them (they are computed otherwise). Returns (segment ids (S,), features
    (S, N_FEATURES) float32), ids sorted ascending.
    """
    height, width = segments.shape
    ids, index = np.unique(segments.reshape(-1), return_inverse=True)
    n = len(ids)
    camera, world, valid = world_points(depth_m, intr, pose, params.min_depth_m, params.max_depth_m)
    valid_flat = valid.reshape(-1)

    def total(values, mask=None):
        weights = values if mask is None else np.where(mask, values, 0.0)
        return np.bincount(index, weights=weights.reshape(-1).astype(np.float64), minlength=n)

    def histogram(bins, n_bins, weights=None, mask=None):
        keep = np.ones(index.shape, bool) if mask is None else mask.reshape(-1)
        w = None if weights is None else weights.reshape(-1)[keep]
        counts = np.bincount(index[keep] * n_bins + bins.reshape(-1)[keep], weights=w, minlength=n * n_bins).reshape(
            n, n_bins
        )
        return counts / np.maximum(counts.sum(axis=1, keepdims=True), 1e-12)

    def mean_std(values, count, mask=None):
        mean = total(values, mask) / np.maximum(count, 1)
        var = total(values * values, mask) / np.maximum(count, 1) - mean**2
        return mean, np.sqrt(np.maximum(var, 0.0))

    def extreme(values, mask, fn, fill):
        out = np.full(n, fill, dtype=np.float64)
        flat = np.where(mask.reshape(-1), values.reshape(-1), fill)
        fn.at(out, index, flat)
        return np.where(out == fill, 0.0, out)

    pixels = np.bincount(index, minlength=n).astype(np.float64)
    n_valid = np.bincount(index, weights=valid_flat.astype(np.float64), minlength=n)
    columns = []
    columns.append(np.log(pixels / (height * width))[:, None])
    columns.append((n_valid / pixels)[:, None])
    v, u = np.mgrid[0:height, 0:width].astype(np.float64)
    row_mean, row_std = mean_std(v / height, pixels)
    col_mean, col_std = mean_std(u / width, pixels)
    columns.append(np.stack([row_mean, col_mean, row_std, col_std], axis=1))

    depth = np.where(valid, depth_m, 0.0).astype(np.float64)
    d_mean, d_std = mean_std(depth, n_valid, valid)
    columns.append(
        np.stack(
            [d_mean, d_std, extreme(depth, valid, np.minimum, np.inf), extreme(depth, valid, np.maximum, -np.inf)],
            axis=1,
        )
    )

    z = world[..., 2].astype(np.float64) - floor_height
    h_mean, h_std = mean_std(z, n_valid, valid)
    columns.append(
        np.stack([h_mean, h_std, extreme(z, valid, np.minimum, np.inf), extreme(z, valid, np.maximum, -np.inf)], axis=1)
    )

    # Planarity from the 3x3 scatter matrix of each segment's world points.
    p = world.astype(np.float64)
    mean = np.stack([total(p[..., a], valid) for a in range(3)], axis=1) / np.maximum(n_valid, 1)[:, None]
    scatter = np.empty((n, 3, 3))
    for a in range(3):
        for b in range(a, 3):
            scatter[:, a, b] = scatter[:, b, a] = (
                total(p[..., a] * p[..., b], valid) / np.maximum(n_valid, 1) - mean[:, a] * mean[:, b]
            )
    eigval, eigvec = np.linalg.eigh(scatter)  # ascending
    eigval = np.maximum(eigval, 0.0)
    enough = n_valid >= 3
    columns.append(np.where(enough[:, None], np.sqrt(eigval[:, ::-1]), 0.0))
    largest = np.maximum(eigval[:, 2], 1e-12)
    columns.append(np.where(enough[:, None], np.stack([eigval[:, 0] / largest, eigval[:, 1] / largest], axis=1), 0.0))
    columns.append(np.where(enough, np.abs(eigvec[:, 2, 0]), 0.0)[:, None])  # z of the smallest-variance axis

    if camera_normals is None:
        camera_normals = pixel_normals(camera, valid, params.normal_step)
    normals = camera_normals @ np.asarray(pose, dtype=np.float32)[:3, :3].T  # world frame
    has_normal = np.any(normals != 0, axis=-1)
    n_normal = np.bincount(index, weights=has_normal.reshape(-1).astype(np.float64), minlength=n)
    mean_normal = (
        np.stack([total(normals[..., a], has_normal) for a in range(3)], axis=1) / np.maximum(n_normal, 1)[:, None]
    )
    columns.append(np.stack([mean_normal[:, 2], np.linalg.norm(mean_normal, axis=1)], axis=1))
    nz_bins = np.clip(((normals[..., 2] + 1.0) / 2.0 * HIST_BINS).astype(np.int64), 0, HIST_BINS - 1)
    columns.append(histogram(nz_bins, HIST_BINS, mask=has_normal))

    footprint = np.where(valid, (depth_m / intr.fx) * (depth_m / intr.fy), 0.0)  # m^2 a pixel covers, fronto-parallel
    columns.append(np.log(total(footprint) + 1e-6)[:, None])

    lab = cv2.cvtColor(color.astype(np.float32) / 255.0, cv2.COLOR_RGB2Lab)
    lab_mean, lab_std = zip(*(mean_std(lab[..., c].astype(np.float64), pixels) for c in range(3)))
    columns.append(np.stack(lab_mean, axis=1) / 100.0)
    columns.append(np.stack(lab_std, axis=1) / 100.0)
    ranges = ((0.0, 100.0), (-80.0, 80.0), (-80.0, 80.0))
    for c, (lo, hi) in enumerate(ranges):
        bins = np.clip(((lab[..., c] - lo) / (hi - lo) * HIST_BINS).astype(np.int64), 0, HIST_BINS - 1)
        columns.append(histogram(bins, HIST_BINS))

    gray = lab[..., 0] / 100.0
    gx = cv2.Sobel(gray, cv2.CV_32F, 1, 0, ksize=3)
    gy = cv2.Sobel(gray, cv2.CV_32F, 0, 1, ksize=3)
    magnitude = np.hypot(gx, gy)
    g_mean, g_std = mean_std(magnitude.astype(np.float64), pixels)
    columns.append(np.stack([g_mean, g_std], axis=1))
    angle = np.mod(np.arctan2(gy, gx), np.pi)
    a_bins = np.clip((angle / np.pi * ORIENTATION_BINS).astype(np.int64), 0, ORIENTATION_BINS - 1)
    columns.append(histogram(a_bins, ORIENTATION_BINS, weights=magnitude.astype(np.float64)))
    laplacian = np.abs(cv2.Laplacian(gray, cv2.CV_32F, ksize=3)).astype(np.float64)
    columns.append((total(laplacian) / pixels)[:, None])

    features = np.concatenate(columns, axis=1).astype(np.float32)
    assert features.shape[1] == N_FEATURES
    return ids, features


def segment_class_counts(segments: np.ndarray, labels: np.ndarray, ids: np.ndarray, n_classes: int) -> np.ndarray:
    """(S, n_classes) pixels of each class in each segment, rows in the order of the sorted `ids`."""
    index = np.searchsorted(ids, segments.reshape(-1))
    flat = index * n_classes + labels.reshape(-1).astype(np.int64)
    return np.bincount(flat, minlength=len(ids) * n_classes).reshape(len(ids), n_classes)


def segment_majority(
    segments: np.ndarray, labels: np.ndarray, ids: np.ndarray, n_classes: int
) -> tuple[np.ndarray, np.ndarray]:
    """(majority class (S,), fraction of the segment's pixels with it) for the sorted `ids`."""
    counts = segment_class_counts(segments, labels, ids, n_classes)
    majority = counts.argmax(axis=1)
    return majority, counts.max(axis=1) / np.maximum(counts.sum(axis=1), 1)

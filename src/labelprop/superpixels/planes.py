"""Dominant planes from depth: normals, Manhattan axes, RANSAC planes (Open3D), plane regions.

Paper 1 (III-A) augments MCG contours with the image boundaries of large planes aligned to
the scene's dominant axes, so that untextured walls become single large superpixels. MCG is
MATLAB-only; here the same plane boundaries constrain a graph-based over-segmentation and
segments lying on one plane with similar colour are merged (`plane_superpixels`).
"""

from __future__ import annotations

import cv2
import numpy as np
import open3d as o3d
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from skimage.color import rgb2lab

from labelprop.config.superpixels import PlanesConfig, SuperpixelsConfig
from labelprop.geometry import Intrinsics, backproject
from labelprop.open3d_threads import single_threaded
from labelprop.superpixels.image import felzenszwalb_segments, relabel, slic_segments


def depth_normals(points: np.ndarray, max_jump: float) -> tuple[np.ndarray, np.ndarray]:
    """Unit normals (H, W, 3) of an organised cloud by central differences, facing the camera.

    Returns (normals, valid); pixels next to missing depth or a depth jump are invalid. A jump
    is a central difference above max_jump * z^2 (a plane seen at a grazing angle changes depth
    by ~z^2 per pixel step, so the threshold grows with z^2 to keep floors).
    """
    z = points[..., 2]
    dx = np.zeros_like(points)
    dy = np.zeros_like(points)
    dx[:, 1:-1] = points[:, 2:] - points[:, :-2]
    dy[1:-1] = points[2:] - points[:-2]
    normals = np.cross(dx, dy)
    norm = np.linalg.norm(normals, axis=-1)
    valid = (z > 0) & (norm > 1e-12)
    limit = max_jump * z * z
    valid[:, 1:-1] &= (z[:, 2:] > 0) & (z[:, :-2] > 0) & (np.abs(dx[:, 1:-1, 2]) < limit[:, 1:-1])
    valid[1:-1] &= (z[2:] > 0) & (z[:-2] > 0) & (np.abs(dy[1:-1, ..., 2]) < limit[1:-1])
    valid[0] = valid[-1] = False
    valid[:, 0] = valid[:, -1] = False
    normals = normals / np.maximum(norm, 1e-12)[..., None]
    facing = np.sum(normals * points, axis=-1) > 0
    normals[facing] *= -1
    return normals.astype(np.float32), valid


def _best_direction(normals: np.ndarray, candidates: np.ndarray, cos_tol: float) -> tuple[np.ndarray, int]:
    """The candidate direction that most normals agree with (either sign), refined by their mean."""
    support = np.abs(candidates @ normals.T) > cos_tol
    best = int(np.argmax(support.sum(axis=1)))
    members = normals[support[best]]
    signs = np.sign(members @ candidates[best])
    axis = (members * signs[:, None]).sum(axis=0)
    return axis / np.linalg.norm(axis), int(support[best].sum())


def manhattan_axes(
    normals: np.ndarray, angle_deg: float, rng: np.random.Generator, n_candidates: int = 200
) -> np.ndarray:
    """Three orthonormal dominant directions (rows) of a set of unit normals (N, 3)."""
    cos_tol = np.cos(np.radians(angle_deg))
    if len(normals) < 3:
        return np.eye(3)
    pick = rng.choice(len(normals), size=min(n_candidates, len(normals)), replace=False)
    first, _ = _best_direction(normals, normals[pick], cos_tol)
    sin_tol = np.sin(np.radians(angle_deg))
    across = normals[np.abs(normals @ first) < sin_tol]
    if len(across) >= 3:
        pick = rng.choice(len(across), size=min(n_candidates, len(across)), replace=False)
        candidates = across[pick] - np.outer(across[pick] @ first, first)
        candidates /= np.linalg.norm(candidates, axis=1, keepdims=True)
        second, _ = _best_direction(across, candidates, cos_tol)
        second -= (second @ first) * first
        second /= np.linalg.norm(second)
    else:  # a single dominant direction: any perpendicular completes the frame
        helper = np.eye(3)[np.argmin(np.abs(first))]
        second = np.cross(first, helper)
        second /= np.linalg.norm(second)
    return np.stack([first, second, np.cross(first, second)])


def refit_plane(points: np.ndarray, plane: np.ndarray) -> np.ndarray:
    """Least-squares plane (unit normal, same orientation) through RANSAC's inliers."""
    centre = points.mean(axis=0)
    normal = np.linalg.svd(points - centre, full_matrices=False)[2][-1]
    if normal @ plane[:3] < 0:
        normal = -normal
    return np.append(normal, -normal @ centre)


def ransac_planes(
    points: np.ndarray, normals: np.ndarray, axes: np.ndarray, params: PlanesConfig, seed: int
) -> list[np.ndarray]:
    """Manhattan-aligned planes (a, b, c, d), unit normal, found one at a time by Open3D RANSAC."""
    cos_tol = np.cos(np.radians(params.angle_deg))
    min_points = max(3, int(params.min_plane_fraction * len(points)))
    single_threaded()  # RANSAC on several threads draws in scheduling order: not reproducible
    o3d.utility.random.seed(int(seed))
    remaining = np.arange(len(points))
    planes = []
    for _ in range(2 * params.max_planes):
        if len(planes) >= params.max_planes or len(remaining) < min_points:
            break
        cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points[remaining].astype(np.float64)))
        model, inliers = cloud.segment_plane(params.distance_m, 3, params.ransac_iterations)
        inliers = np.asarray(inliers, dtype=np.int64)
        if len(inliers) < min_points:
            break
        plane = np.asarray(model, dtype=np.float64)
        plane /= np.linalg.norm(plane[:3])
        agree = np.abs(normals[remaining[inliers]] @ plane[:3]) > cos_tol
        aligned = np.max(np.abs(axes @ plane[:3])) > cos_tol
        if aligned and agree.sum() >= min_points:
            planes.append(refit_plane(points[remaining[inliers[agree]]], plane))
            remaining = np.delete(remaining, inliers[agree])
        else:  # a slanted or non-planar cluster: drop its points and look further
            remaining = np.delete(remaining, inliers)
    return planes


def plane_regions(
    points: np.ndarray, normals: np.ndarray, valid: np.ndarray, planes: list[np.ndarray], params: PlanesConfig
) -> np.ndarray:
    """(H, W) int32 map of large connected plane regions (1..n), 0 off every dominant plane."""
    height, width = points.shape[:2]
    regions = np.zeros((height, width), dtype=np.int32)
    if not planes:
        return regions
    model = np.stack(planes)
    distance = np.abs(points @ model[:, :3].T + model[:, 3])
    agree = np.abs(normals @ model[:, :3].T) > np.cos(np.radians(params.angle_deg))
    member = (distance < params.distance_m) & agree & valid[..., None]
    distance[~member] = np.inf
    nearest = np.argmin(distance, axis=-1)
    on_plane = member.any(axis=-1)
    min_area = params.min_plane_fraction * height * width
    next_id = 1
    for index in range(len(planes)):
        mask = (on_plane & (nearest == index)).astype(np.uint8)
        mask = cv2.morphologyEx(mask, cv2.MORPH_OPEN, np.ones((3, 3), np.uint8))
        count, components, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=4)
        for component in range(1, count):
            if stats[component, cv2.CC_STAT_AREA] >= min_area:
                regions[components == component] = next_id
                next_id += 1
    return regions


def find_plane_regions(depth_m: np.ndarray, intr: Intrinsics, params: PlanesConfig, seed: int) -> np.ndarray:
    """Full-resolution plane-region map of one depth frame (normals and RANSAC at `stride`)."""
    stride = max(1, int(params.stride))
    points = backproject(depth_m, intr)
    small = cv2.blur(points[::stride, ::stride], (3, 3)) if stride > 1 else points
    small[depth_m[::stride, ::stride] <= 0] = 0
    normals, valid = depth_normals(small, params.max_depth_jump * stride)
    rng = np.random.default_rng(seed)
    axes = manhattan_axes(normals[valid], params.angle_deg, rng)
    planes = ransac_planes(small[valid], normals[valid], axes, params, seed)
    height, width = depth_m.shape
    up = lambda a: cv2.resize(a, (width, height), interpolation=cv2.INTER_NEAREST)  # noqa: E731
    normals_full = up(normals)
    valid_full = up(valid.astype(np.uint8)).astype(bool) & (depth_m > 0)
    return plane_regions(points, normals_full, valid_full, planes, params)


def merge_on_planes(segments: np.ndarray, regions: np.ndarray, lab: np.ndarray, threshold: float) -> np.ndarray:
    """Merge 4-adjacent segments inside one plane region whose mean Lab colours are close."""
    n = int(segments.max()) + 1
    counts = np.bincount(segments.ravel(), minlength=n).astype(np.float64)
    means = np.stack([np.bincount(segments.ravel(), lab[..., c].ravel(), minlength=n) for c in range(3)], axis=1)
    means /= np.maximum(counts, 1)[:, None]
    # plane of each segment: the region most of its pixels lie in (0 = none)
    region_of = np.zeros(n, dtype=np.int64)
    pairs = segments.ravel().astype(np.int64) * (int(regions.max()) + 1) + regions.ravel()
    uniq, votes = np.unique(pairs, return_counts=True)
    order = np.lexsort((-votes, uniq // (int(regions.max()) + 1)))
    seg_ids = uniq[order] // (int(regions.max()) + 1)
    first = np.r_[True, seg_ids[1:] != seg_ids[:-1]]
    region_of[seg_ids[first]] = uniq[order][first] % (int(regions.max()) + 1)
    a = np.concatenate([segments[:, :-1].ravel(), segments[:-1].ravel()])
    b = np.concatenate([segments[:, 1:].ravel(), segments[1:].ravel()])
    keep = (a != b) & (region_of[a] > 0) & (region_of[a] == region_of[b])
    a, b = a[keep], b[keep]
    close = np.linalg.norm(means[a] - means[b], axis=1) < threshold
    graph = coo_matrix((np.ones(close.sum()), (a[close], b[close])), shape=(n, n))
    _, merged = connected_components(graph, directed=False)
    return relabel(merged[segments])


def plane_superpixels(
    color: np.ndarray, depth_m: np.ndarray, intr: Intrinsics, params: SuperpixelsConfig, scale: float, seed: int
) -> tuple[np.ndarray, np.ndarray]:
    """Superpixels that never cross a dominant-plane boundary and are large on untextured planes.

    Returns (segments at full size, plane regions at the working size). Everything runs on the
    image resized by `scale` (normals and RANSAC on every planes.stride-th pixel of that). The
    plane-region id enters the graph-based segmentation as an extra, strongly weighted channel:
    plane boundaries become contours no segment crosses.
    """
    planes = params.planes
    height, width = depth_m.shape
    work = (max(1, round(width * scale)), max(1, round(height * scale)))
    if scale != 1.0:
        small_color = cv2.resize(color, work, interpolation=cv2.INTER_AREA)
        small_depth = cv2.resize(depth_m, work, interpolation=cv2.INTER_NEAREST)
        small_intr = intr.scaled(*work)
    else:
        small_color, small_depth, small_intr = color, depth_m, intr
    small_regions = find_plane_regions(small_depth, small_intr, planes, seed)
    lab = rgb2lab(small_color).astype(np.float32)
    if planes.base == "felzenszwalb":
        image = np.concatenate(
            [small_color.astype(np.float32) / 255.0, (small_regions * 10.0).astype(np.float32)[..., None]], axis=-1
        )
        segments = felzenszwalb_segments(image, params.felzenszwalb, scale)
    elif planes.base == "slic":
        image = np.concatenate([lab, (small_regions * 1000.0).astype(np.float32)[..., None]], axis=-1)
        segments = slic_segments(image, params.slic, scale)
    else:
        raise ValueError(f"superpixels.planes.base must be felzenszwalb or slic, found {planes.base!r}")
    segments = merge_on_planes(segments, small_regions, lab, planes.merge_color)
    if scale != 1.0:
        segments = relabel(cv2.resize(segments, (width, height), interpolation=cv2.INTER_NEAREST))
    return segments, small_regions

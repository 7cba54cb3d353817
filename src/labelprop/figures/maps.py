"""Fig. 4: rendered views of the semantic maps. Open3D's offscreen renderer needs a display, so
the voxels are splatted into a virtual pinhole camera with labelprop.geometry's projection and
z-buffer instead: each voxel covers a square as large as its projected size."""

from __future__ import annotations

import numpy as np

from labelprop.config.mapping import MappingConfig
from labelprop.geometry import Intrinsics, invert_rigid, project, transform_points, zbuffer


def look_at(eye: np.ndarray, target: np.ndarray, up=(0.0, 0.0, 1.0)) -> np.ndarray:
    """Camera-to-world pose (OpenCV axes: x right, y down, z forward) at `eye` looking at `target`."""
    forward = np.asarray(target, float) - np.asarray(eye, float)
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, up)
    if np.linalg.norm(right) < 1e-9:
        right = np.cross(forward, (0.0, 1.0, 0.0))
    right /= np.linalg.norm(right)
    down = np.cross(forward, right)
    pose = np.eye(4)
    pose[:3, 0], pose[:3, 1], pose[:3, 2], pose[:3, 3] = right, down, forward, eye
    return pose


def overview_pose(pose: np.ndarray, target: np.ndarray, back_off_m: float, raise_m: float) -> np.ndarray:
    """A view from behind and above a frame's camera, looking at `target`."""
    forward = pose[:3, 2].copy()
    forward[2] = 0.0
    forward /= max(np.linalg.norm(forward), 1e-9)
    eye = pose[:3, 3] - back_off_m * forward + np.array([0.0, 0.0, raise_m])
    return look_at(eye, target)


def render_points(
    points: np.ndarray,
    colors: np.ndarray,
    pose: np.ndarray,
    intr: Intrinsics,
    voxel_size: float,
    background=(255, 255, 255),
) -> np.ndarray:
    """(H, W, 3) uint8 view of coloured points (N, 3) from camera-to-world `pose`."""
    camera = transform_points(invert_rigid(pose), np.asarray(points, np.float64))
    index, u, v, z = project(camera, intr)
    radius = np.ceil(0.5 * voxel_size * intr.fx / np.maximum(z, 1e-6)).astype(np.int64)
    us, vs, zs, ids = [], [], [], []
    for dv in range(-int(radius.max(initial=0)), int(radius.max(initial=0)) + 1):
        for du in range(-int(radius.max(initial=0)), int(radius.max(initial=0)) + 1):
            keep = (np.abs(du) <= radius) & (np.abs(dv) <= radius)
            uu, vv = u[keep] + du, v[keep] + dv
            inside = (uu >= 0) & (uu < intr.width) & (vv >= 0) & (vv < intr.height)
            us.append(uu[inside]), vs.append(vv[inside]), zs.append(z[keep][inside]), ids.append(index[keep][inside])
    image = np.empty((intr.height, intr.width, 3), np.uint8)
    image[:] = background
    if not us or not sum(len(x) for x in us):
        return image
    _, winner = zbuffer(np.concatenate(us), np.concatenate(vs), np.concatenate(zs), intr)
    hit = winner >= 0
    image[hit] = np.asarray(colors)[np.concatenate(ids)[winner[hit]]]
    return image


def map_figure(
    arrays: dict, poses: dict, frame_ids: list[str], classes, mapping: MappingConfig, intr: Intrinsics, path, title: str
) -> None:
    """One row: the map in its colours, ground truth, majority vote (baseline), dense CRF (ours)."""
    from labelprop.figures.common import image_grid

    fig, voxel = mapping.figure, mapping.voxel_size
    middle = poses[frame_ids[len(frame_ids) // 2]]
    centroid = arrays["centroid"]
    target = np.median(centroid, axis=0) if len(centroid) else middle[:3, 3]
    view = overview_pose(middle, target, fig.back_off_m, fig.raise_m)
    camera = intr.scaled(fig.width, fig.height)
    palette = np.asarray(classes.colors, np.uint8)
    known = arrays["truth"] > 0
    accuracy = {
        k: float(np.mean(arrays[k][known] == arrays["truth"][known])) * 100 if known.any() else float("nan")
        for k in ("baseline", "ours")
    }
    images = [
        render_points(centroid, np.clip(arrays["color"], 0, 255).astype(np.uint8), view, camera, voxel),
        render_points(centroid, palette[arrays["truth"]], view, camera, voxel),
        render_points(centroid, palette[arrays["baseline"]], view, camera, voxel),
        render_points(centroid, palette[arrays["ours"]], view, camera, voxel),
    ]
    titles = [
        "colour",
        "ground truth",
        f"majority vote ({accuracy['baseline']:.1f} %)",
        f"dense CRF ({accuracy['ours']:.1f} %)",
    ]
    image_grid([images], titles, [title], path)

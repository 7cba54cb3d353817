"""Writers of NYU Depth v2's labelled-set files in their real formats, for tests: the MATLAB
v7.3 (HDF5) nyu_depth_v2_labeled.mat and the MATLAB v5 splits.mat, plus small rendered rooms
(floor, back wall, a picture) seen by tilted cameras to fill them."""

from __future__ import annotations

import numpy as np

ROOM_NAMES = ["wall", "floor", "picture", "lamp"]  # raw ids 1..4; 'lamp' is not an nyu12 class


def write_labeled_mat(path, colors, depth_m, labels, names, scenes, raw_files):
    """colors (N, H, W, 3) uint8, depth_m (N, H, W), labels (N, H, W) raw 1-based name ids."""
    import h5py

    with h5py.File(path, "w") as f:
        refs = f.create_group("#refs#")

        def cell(key, strings):
            data = f.create_dataset(key, (1, len(strings)), dtype=h5py.ref_dtype)
            for k, s in enumerate(strings):
                refs.create_dataset(f"{key}{k}", data=np.array([ord(c) for c in s], dtype=np.uint16)[:, None])
                data[0, k] = refs[f"{key}{k}"].ref

        f["images"] = colors.transpose(0, 3, 2, 1)
        f["depths"] = depth_m.transpose(0, 2, 1).astype(np.float32)
        f["labels"] = labels.transpose(0, 2, 1).astype(np.uint16)
        cell("names", names)
        cell("scenes", scenes)
        cell("rawDepthFilenames", raw_files)


def write_splits(path, train, test):
    """0-based index lists -> splits.mat with 1-based column vectors, as NYU ships it."""
    import scipy.io

    scipy.io.savemat(
        path,
        {
            "trainNdxs": np.asarray(train, dtype=np.float64)[:, None] + 1,
            "testNdxs": np.asarray(test, dtype=np.float64)[:, None] + 1,
        },
    )


def camera_rotation(pitch_deg: float, roll_deg: float) -> np.ndarray:
    """Camera-to-world rotation (world z up, y forward) of a camera pitched down and rolled."""
    p, r = np.radians(pitch_deg), np.radians(roll_deg)
    level = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])  # camera x, y (down), z (forward)
    pitch = np.array([[1.0, 0.0, 0.0], [0.0, np.cos(p), np.sin(p)], [0.0, -np.sin(p), np.cos(p)]])
    roll = np.array([[np.cos(r), -np.sin(r), 0.0], [np.sin(r), np.cos(r), 0.0], [0.0, 0.0, 1.0]])
    return level @ pitch @ roll


def render_room(intr, height_m: float, pitch_deg: float, roll_deg: float, wall_m: float, rng):
    """(colour, depth in metres, raw label ids) of a floor at z = 0, a wall at y = wall_m with a
    picture on it, seen from (0, 0, height_m)."""
    u, v = np.meshgrid(np.arange(intr.width), np.arange(intr.height))
    rays = np.stack([(u - intr.cx) / intr.fx, (v - intr.cy) / intr.fy, np.ones_like(u, dtype=float)], axis=-1)
    world = rays @ camera_rotation(pitch_deg, roll_deg).T
    with np.errstate(divide="ignore", invalid="ignore"):
        t_floor = np.where(world[..., 2] < 0, -height_m / world[..., 2], np.inf)
        t_wall = np.where(world[..., 1] > 0, wall_m / world[..., 1], np.inf)
    depth = np.minimum(t_floor, t_wall)
    on_wall = t_wall < t_floor
    hit = world * depth[..., None] + np.array([0.0, 0.0, height_m])
    picture = on_wall & (np.abs(hit[..., 0]) < 0.5) & (hit[..., 2] > 1.0) & (hit[..., 2] < 1.5)
    labels = np.where(picture, 3, np.where(on_wall, 1, 2)).astype(np.uint16)
    palette = np.array([[0, 0, 0], [205, 195, 175], [115, 80, 50], [40, 60, 165]], dtype=np.float64)
    color = palette[labels] * rng.uniform(0.85, 1.15) + rng.normal(0.0, 6.0, labels.shape + (3,))
    depth = np.where(np.isfinite(depth) & (depth < 9.0), depth, 0.0) * (1.0 + rng.normal(0.0, 0.003, depth.shape))
    return np.clip(color, 0, 255).astype(np.uint8), depth, labels


def write_room_set(folder, n_images: int, width: int = 96, height: int = 72, seed: int = 0):
    """A labelled .mat of `n_images` rooms plus a splits.mat (the last third tests)."""
    from labelprop.datasets.nyu import color_intrinsics

    rng = np.random.default_rng(seed)
    intr = color_intrinsics(width, height)
    frames = [
        render_room(intr, rng.uniform(1.2, 1.6), rng.uniform(10, 30), rng.uniform(-8, 8), rng.uniform(2.5, 4.0), rng)
        for _ in range(n_images)
    ]
    colors, depths, labels = (np.stack(column) for column in zip(*frames))
    scenes = [f"room_{k:04d}" for k in range(n_images)]
    mat, splits = folder / "nyu_depth_v2_labeled.mat", folder / "splits.mat"
    write_labeled_mat(
        mat, colors, depths, labels, ROOM_NAMES, scenes, [f"{s}/d-0.0-{k}.pgm" for k, s in enumerate(scenes)]
    )
    n_test = max(1, n_images // 3)
    write_splits(splits, range(n_images - n_test), range(n_images - n_test, n_images))
    return mat, splits

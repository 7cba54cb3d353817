"""Labelled maps on disk: a PLY point cloud with class colours (MeshLab, CloudCompare, Open3D)
and an .npz with everything the tables and figures need."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import open3d as o3d

from labelprop.errors import InputError
from labelprop.io.atomic import atomic_path, atomic_savez

MAP_ARRAYS = ("centroid", "color", "count", "truth", "baseline", "ours")


def write_labelled_ply(path: str | Path, points: np.ndarray, labels: np.ndarray, colors: np.ndarray) -> None:
    """points (V, 3) metres, labels (V,) class ids, colors: the class set's (C, 3) uint8 palette."""
    cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(np.asarray(points, dtype=np.float64)))
    cloud.colors = o3d.utility.Vector3dVector(np.asarray(colors, dtype=np.float64)[labels] / 255.0)
    with atomic_path(path) as tmp:  # the temporary name keeps the .ply suffix Open3D reads the format from
        if not o3d.io.write_point_cloud(str(tmp), cloud, write_ascii=False):
            raise OSError(f"Open3D could not write {path}")
        tmp.chmod(0o644)  # readable by the viewers of other users, like any exported model


def read_labelled_ply(path: str | Path, colors: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(points, class ids) of a PLY written by write_labelled_ply, labels recovered from the colours."""
    cloud = o3d.io.read_point_cloud(str(path))
    rgb = np.round(np.asarray(cloud.colors) * 255).astype(np.int64)
    palette = np.asarray(colors, dtype=np.int64)
    match = np.all(rgb[:, None, :] == palette[None], axis=2)
    if len(rgb) and not match.any(axis=1).all():
        raise InputError(path, "point colours that are not class colours: not a labelled map of this class set")
    return np.asarray(cloud.points), match.argmax(axis=1)


def write_map_arrays(path: str | Path, arrays: dict[str, np.ndarray]) -> None:
    atomic_savez(path, **{k: arrays[k] for k in MAP_ARRAYS})


def read_map_arrays(path: str | Path) -> dict[str, np.ndarray]:
    path = Path(path)
    if not path.is_file():
        raise InputError(path, "map file is missing: run the mapping_map rule first")
    with np.load(path, allow_pickle=False) as data:
        missing = set(MAP_ARRAYS) - set(data.files)
        if missing:
            raise InputError(path, f"not a map file: arrays {sorted(missing)} are missing (re-run mapping_map)")
        return {k: data[k] for k in MAP_ARRAYS}

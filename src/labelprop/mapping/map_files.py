"""Labelled maps on disk: a PLY point cloud with class colours and a `label` vertex property
(MeshLab, CloudCompare, Open3D, plyfile) and an .npz with everything the tables and figures need."""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np

from labelprop.errors import InputError
from labelprop.io.atomic import atomic_path, atomic_savez

MAP_ARRAYS = ("centroid", "color", "count", "truth", "baseline", "ours")

# The vertex layout of ScanNet's labelled meshes (*_vh_clean_2.labels.ply, less alpha): position,
# the class colour, and the class id itself, so a reader needs no palette to get the labels back.
PLY_PROPERTIES = (
    ("x", "float", "<f4"),
    ("y", "float", "<f4"),
    ("z", "float", "<f4"),
    ("red", "uchar", "u1"),
    ("green", "uchar", "u1"),
    ("blue", "uchar", "u1"),
    ("label", "ushort", "<u2"),
)
PLY_VERTEX = np.dtype([(name, dtype) for name, _, dtype in PLY_PROPERTIES])
PLY_HEADER_PROPERTIES = [f"property {kind} {name}" for name, kind, _ in PLY_PROPERTIES]


def write_labelled_ply(
    path: str | Path, points: np.ndarray, labels: np.ndarray, colors: np.ndarray, names: Sequence[str] = ()
) -> None:
    """points (V, 3) metres, labels (V,) class ids, colors: the class set's (C, 3) uint8 palette,
    names: its class names, written as header comments (`comment label 3 chair`).

    Written by hand in binary little-endian: Open3D's writer keeps no property beyond colour."""
    points, labels = np.asarray(points), np.asarray(labels)
    if points.ndim != 2 or points.shape[1] != 3 or labels.shape != (len(points),):
        raise ValueError(f"points must be (V, 3) and labels (V,), got {points.shape} and {labels.shape}")
    vertices = np.empty(len(points), dtype=PLY_VERTEX)
    for axis, name in enumerate("xyz"):
        vertices[name] = points[:, axis]
    rgb = np.asarray(colors, dtype=np.uint8)[labels]
    for channel, name in enumerate(("red", "green", "blue")):
        vertices[name] = rgb[:, channel]
    vertices["label"] = labels
    header = ["ply", "format binary_little_endian 1.0"]
    header += [f"comment label {class_id} {name}" for class_id, name in enumerate(names)]
    header.append(f"element vertex {len(vertices)}")
    header += PLY_HEADER_PROPERTIES
    header.append("end_header")
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as stream:
            stream.write(("\n".join(header) + "\n").encode("ascii"))
            stream.write(vertices.tobytes())
        tmp.chmod(0o644)  # readable by the viewers of other users, like any exported model


def read_labelled_ply(path: str | Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(points (V, 3), colours (V, 3) uint8, class ids (V,)) of a PLY written by write_labelled_ply."""
    path = Path(path)
    if not path.is_file():
        raise InputError(path, "labelled map is missing")
    data = path.read_bytes()
    end = data.find(b"end_header\n")
    if not data.startswith(b"ply\n") or end < 0:
        raise InputError(path, "not a PLY file (no ply ... end_header header)")
    lines = data[:end].decode("ascii", "replace").splitlines()
    elements = [line.split() for line in lines if line.startswith("element ")]
    if (
        "format binary_little_endian 1.0" not in lines
        or [line for line in lines if line.startswith("property ")] != PLY_HEADER_PROPERTIES
        or len(elements) != 1
        or elements[0][1] != "vertex"
    ):
        raise InputError(path, "not a labelled map: write it with write_labelled_ply (x y z red green blue label)")
    count = int(elements[0][2])
    body = data[end + len(b"end_header\n") :]
    if len(body) != count * PLY_VERTEX.itemsize:
        raise InputError(
            path, f"truncated: {count} vertices need {count * PLY_VERTEX.itemsize} bytes, found {len(body)}"
        )
    vertices = np.frombuffer(body, dtype=PLY_VERTEX)
    points = np.stack([vertices[a] for a in "xyz"], axis=1).astype(np.float64)
    colors = np.stack([vertices[c] for c in ("red", "green", "blue")], axis=1)
    return points, colors, vertices["label"].astype(np.int64)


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

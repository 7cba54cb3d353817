"""A plain folder of one's own RGB-D recording (RealSense, Azure Kinect, a phone's depth capture):

    <folder>/color/<stem>.png|jpg|jpeg     8-bit colour, frames in file-name order
    <folder>/depth/<stem>.png              uint16 depth, `depth_scale` counts per metre (default 1000: mm)
    <folder>/intrinsics.json | .txt        the colour camera (see read_camera)
    <folder>/poses.txt                     optional: camera-to-world, TUM format, one line per frame in order
    <folder>/annotations/<stem>.json       optional: LabelMe files; their frames become keyframes

Depth must be registered to colour (same size, same camera), as every SDK can export it. Without
poses.txt the store has no poses and the workflow estimates them (poses=odometry). There are
no timestamps in the format: frame n is at n / frame_rate seconds. Labels come only from LabelMe
files in annotations/ (labelprop.datasets.ingest.with_annotations, at every ingest): `labelprop
suggest` writes them there, empty, for a person to draw on.
"""

from __future__ import annotations

import json
from functools import partial
from pathlib import Path

import numpy as np

from labelprop.classes import ClassSet
from labelprop.datasets.camera_files import read_intrinsic_matrix, read_numbers
from labelprop.datasets.real import (
    MM_PER_METRE,
    Plan,
    ReadOptions,
    SourceFrame,
    color_format_for,
    select_frames,
    sequence_meta,
)
from labelprop.datasets.tum import _load as load_frame  # colour, and depth in counts per metre, as TUM reads them
from labelprop.errors import InputError
from labelprop.io import read_color, read_tum_poses
from labelprop.io.framestore import FRAME_ID

COLOR_SUFFIXES = (".png", ".jpg", ".jpeg")
INTRINSICS_FILES = ("intrinsics.json", "intrinsics.txt")


def read_intrinsics_json(path: Path) -> tuple[tuple[float, float, float, float], tuple[int, int] | None]:
    """((fx, fy, cx, cy), (width, height) or None) of an Open3D PinholeCameraIntrinsic JSON
    (`intrinsic_matrix`: 9 numbers, column-major) or a plain {"fx", "fy", "cx", "cy"} object."""
    try:
        data = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise InputError(path, f"not a readable JSON file ({exc})") from exc
    size = (
        (int(data["width"]), int(data["height"]))
        if isinstance(data, dict) and "width" in data and "height" in data
        else None
    )
    if isinstance(data, dict) and all(k in data for k in ("fx", "fy", "cx", "cy")):
        return tuple(float(data[k]) for k in ("fx", "fy", "cx", "cy")), size
    matrix = data.get("intrinsic_matrix") if isinstance(data, dict) else None
    if not isinstance(matrix, list) or len(matrix) != 9:
        raise InputError(path, "expected Open3D's 'intrinsic_matrix' (9 numbers, column-major) or keys fx, fy, cx, cy")
    k = np.asarray(matrix, dtype=float).reshape(3, 3).T  # column-major -> K
    return (float(k[0, 0]), float(k[1, 1]), float(k[0, 2]), float(k[1, 2])), size


def read_intrinsics_txt(path: Path) -> tuple[float, float, float, float]:
    """(fx, fy, cx, cy) of a text file holding either those four numbers or a row-major 3x3 K."""
    values = read_numbers(path, "intrinsics")
    if values.size == 4:
        return tuple(float(v) for v in values)
    return read_intrinsic_matrix(path)


def read_camera(
    source: Path, options: ReadOptions
) -> tuple[tuple[float, float, float, float], tuple[int, int] | None, Path | None]:
    """The camera: dataset.intrinsics if set, else intrinsics.json or intrinsics.txt."""
    if options.intrinsics is not None:
        return tuple(float(v) for v in options.intrinsics), None, None
    for name in INTRINSICS_FILES:
        path = source / name
        if path.is_file():
            if path.suffix == ".json":
                camera, size = read_intrinsics_json(path)
                return camera, size, path
            return read_intrinsics_txt(path), None, path
    raise InputError(
        source,
        "no intrinsics.json or intrinsics.txt: write the colour camera's calibration there "
        "(Open3D JSON, 'fx fy cx cy', or a 3x3 matrix) or give it as --intrinsics FX FY CX CY (dataset.intrinsics)",
    )


def color_frames(source: Path) -> list[Path]:
    folder = source / "color"
    if not folder.is_dir():
        raise InputError(folder, "colour folder is missing: put the frames in color/ (png or jpg) beside depth/")
    frames = sorted(p for p in folder.iterdir() if p.suffix.lower() in COLOR_SUFFIXES)
    if not frames:
        raise InputError(folder, "holds no .png or .jpg frames (empty sequence)")
    bad = [p.name for p in frames if not FRAME_ID.match(p.stem)]
    if bad:
        raise InputError(
            folder / bad[0], "frame file names may hold only letters, digits, '_', '-' and '.': rename the frames"
        )
    return frames


def read_poses(path: Path, n_frames: int) -> list[np.ndarray]:
    _, poses = read_tum_poses(path)
    if len(poses) != n_frames:
        raise InputError(
            path,
            f"holds {len(poses)} poses for {n_frames} colour frames: write one pose per frame, in frame "
            "order, or remove poses.txt to have them estimated",
        )
    return list(poses)


def plan(source: str | Path, name: str, classes: ClassSet, options: ReadOptions) -> Plan:
    source = Path(source)
    if not source.is_dir():
        raise InputError(source, "recording folder is missing (it needs color/, depth/ and intrinsics.json or .txt)")
    colors = color_frames(source)
    depth_folder = source / "depth"
    if not depth_folder.is_dir():
        raise InputError(
            depth_folder,
            "depth folder is missing: put one uint16 PNG per colour frame in depth/ "
            "(same file name, registered to colour)",
        )
    camera, camera_size, camera_file = read_camera(source, options)
    height, width = read_color(colors[0]).shape[:2]
    if camera_size is not None and camera_size != (width, height):
        raise InputError(
            camera_file,
            f"calibrates a {camera_size[0]}x{camera_size[1]} camera but the frames are {width}x{height}: "
            "use the calibration of the stream the frames come from, or give it as --intrinsics FX FY CX CY "
            "(dataset.intrinsics)",
        )
    counts = float(options.depth_scale or MM_PER_METRE)
    if counts <= 0:
        raise InputError(
            source,
            f"depth scale must be positive counts per metre, found {counts}: give --depth-scale (dataset.depth_scale)",
        )
    poses_file = source / "poses.txt"
    poses = read_poses(poses_file, len(colors)) if poses_file.is_file() else None
    color_format = color_format_for(colors[0].suffix.replace(".jpeg", ".jpg"), options)
    size = (width, height)
    meta = sequence_meta(name, "folder", source, size, camera, classes, color_format, depth_counts_per_metre=counts)
    frames = []
    for index in select_frames(len(colors), options):
        color_path = colors[index]
        depth_path = depth_folder / f"{color_path.stem}.png"
        if not depth_path.is_file():
            raise InputError(
                depth_path, f"depth frame is missing (colour frame {color_path.name} needs depth/{color_path.stem}.png)"
            )
        frames.append(
            SourceFrame(
                frame_id=color_path.stem,
                timestamp=index / options.frame_rate,
                load=partial(load_frame, color_path, depth_path, (width, height), counts),
                pose=None if poses is None else poses[index],
            )
        )
    return Plan(meta, frames)

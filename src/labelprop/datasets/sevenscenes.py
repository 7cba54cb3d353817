"""Microsoft 7-Scenes sequences: frame-NNNNNN.{color.png|color.jpg, depth.png, pose.txt}.

Depth is uint16 millimetres with 65535 (original release) or 0 meaning no measurement; poses
are 4x4 camera-to-world in metres (KinectFusion). There are no timestamps (frames are at the
sensor rate, `frame_rate`) and no semantic labels, so the store has no keyframes.
"""

from __future__ import annotations

import re
from functools import partial
from pathlib import Path

import numpy as np

from labelprop.classes import ClassSet
from labelprop.datasets.camera_files import nearest_rigid, read_intrinsic_matrix, read_numbers
from labelprop.datasets.real import (
    LoadedFrame,
    Plan,
    ReadOptions,
    SourceFrame,
    camera_at,
    color_format_for,
    select_frames,
    sequence_meta,
)
from labelprop.errors import InputError
from labelprop.io import read_color, read_uint16
from labelprop.io.images import check_depth_measured

FRAME = re.compile(r"^frame-(\d+)\.color\.(png|jpg)$")
DEFAULT_INTRINSICS = (585.0, 585.0, 320.0, 240.0)  # the 7-Scenes Kinect, stated by its authors
MISSING = 65535


def read_depth(path: Path, size=None) -> np.ndarray:
    depth = read_uint16(path, size).copy()
    depth[depth == MISSING] = 0
    check_depth_measured(path, depth)
    return depth


def read_pose(path: Path) -> np.ndarray:
    values = read_numbers(path, "pose")
    if values.size != 16:
        raise InputError(path, f"expected a 4x4 camera-to-world matrix (16 numbers), found {values.size}")
    return nearest_rigid(values.reshape(4, 4), path)


def _load(color_path: Path, depth_path: Path, size) -> LoadedFrame:
    return LoadedFrame(read_color(color_path, size), read_depth(depth_path, size))


def plan(source: str | Path, name: str, classes: ClassSet, options: ReadOptions) -> Plan:
    source = Path(source)
    if not source.is_dir():
        raise InputError(source, "7-Scenes sequence folder is missing")
    colors = sorted((int(m.group(1)), p) for p in source.iterdir() if (m := FRAME.match(p.name)))
    if not colors:
        raise InputError(source, "no frame-NNNNNN.color.png|jpg files: not a 7-Scenes sequence folder (empty sequence)")
    intrinsics_file = source / "camera-intrinsics.txt"
    if options.intrinsics is not None:
        camera = options.intrinsics
    elif intrinsics_file.is_file():
        camera = read_intrinsic_matrix(intrinsics_file)
    else:
        camera = None  # the default, scaled to the colour frames' size once the first is read
    first = read_color(colors[0][1])
    height, width = first.shape[:2]
    if camera is None:
        camera = camera_at(DEFAULT_INTRINSICS, width, height)  # the default is for 640x480
    size = (width, height)
    color_format = color_format_for(colors[0][1].suffix, options)
    meta = sequence_meta(name, "sevenscenes", source, size, camera, classes, color_format)
    frames = []
    for index in select_frames(len(colors), options):
        number, color_path = colors[index]
        stem = color_path.name.split(".")[0]
        depth_path = source / f"{stem}.depth.png"
        if not depth_path.is_file():
            raise InputError(depth_path, "depth frame is missing (every colour frame needs its depth)")
        frames.append(
            SourceFrame(
                frame_id=f"{number:06d}",
                timestamp=number / options.frame_rate,
                load=partial(_load, color_path, depth_path, size),
                pose=read_pose(source / f"{stem}.pose.txt"),
            )
        )
    return Plan(meta, frames)

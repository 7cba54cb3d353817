"""SUN3D sequences: intrinsics.txt, image/, depth/, extrinsics/ and annotation/index.json.

- image/<frame>-<timestamp>.jpg and depth/<frame>-<timestamp>.png (timestamps in microseconds);
  every image takes the depth of nearest timestamp (the SUN3D toolbox rule).
- depth PNGs store millimetres with the 16 bits rotated: d = (raw >> 3) | (raw << 13).
- extrinsics/: the last file (sorted) is the newest trajectory, 3 rows of a 3x4
  camera-to-world matrix per image.
- annotation/index.json: LabelMe-style `objects` (names with an instance suffix, 'chair:2')
  and `frames` (one entry per image, each with `polygon`s of x, y vertices and an `object`
  index). The annotated frames are the keyframes; their polygons become the label maps.
"""

from __future__ import annotations

import json
import re
from functools import partial
from pathlib import Path

import numpy as np

from labelprop.classes import ClassSet
from labelprop.datasets.associate import associate, first_repeat
from labelprop.datasets.camera_files import nearest_rigid, read_intrinsic_matrix, read_numbers
from labelprop.datasets.real import (
    LoadedFrame,
    Plan,
    ReadOptions,
    SourceFrame,
    color_format_for,
    select_frames,
    sequence_meta,
)
from labelprop.errors import InputError
from labelprop.io import read_color, read_uint16
from labelprop.io.images import check_depth_measured
from labelprop.labelme.polygons import Polygon, class_ids, rasterise

NAME = re.compile(r"^(\d+)-(\d+)\.(jpg|png)$")
TIMESTAMP_UNIT = 1e-6  # file-name timestamps are microseconds


def decode_depth(raw: np.ndarray) -> np.ndarray:
    """SUN3D's stored depth -> millimetres: undo the 3-bit rotation of the 16-bit value."""
    raw = np.asarray(raw, dtype=np.uint16)
    return (raw >> np.uint16(3)) | (raw << np.uint16(13))


def encode_depth(mm: np.ndarray) -> np.ndarray:
    """Millimetres -> SUN3D's stored depth (the inverse rotation), for writing fixtures."""
    mm = np.asarray(mm, dtype=np.uint16)
    return (mm << np.uint16(3)) | (mm >> np.uint16(13))


def list_frames(folder: Path, suffix: str) -> tuple[list[Path], np.ndarray, list[str]]:
    if not folder.is_dir():
        raise InputError(folder, "folder is missing (a SUN3D sequence has image/ and depth/)")
    found = []
    for path in folder.iterdir():
        match = NAME.match(path.name)
        if match and match.group(3) == suffix:
            found.append((int(match.group(2)), match.group(1), path))
    if not found:
        raise InputError(folder, f"no <frame>-<timestamp>.{suffix} files (empty sequence)")
    found.sort()
    repeat = first_repeat([t for t, _, _ in found])
    if repeat is not None:
        first, again = (found[i][2].name for i in repeat)
        raise InputError(
            folder,
            f"{first} and {again} carry the same timestamp: every frame needs its own time "
            "(a frame copied under two numbers?); remove the duplicate file",
        )
    return (
        [p for _, _, p in found],
        np.array([t for t, _, _ in found], dtype=float) * TIMESTAMP_UNIT,
        [f for _, f, _ in found],
    )


def read_extrinsics(folder: Path, n_images: int) -> list[np.ndarray] | None:
    """Camera-to-world 4x4 per image from the newest extrinsics file, or None without one."""
    files = sorted(folder.glob("*.txt")) if folder.is_dir() else []
    if not files:
        return None
    path = files[-1]
    values = read_numbers(path, "extrinsics")
    if values.size % 12 or values.size // 12 != n_images:
        raise InputError(
            path, f"holds {values.size / 12:g} 3x4 poses for {n_images} images: extrinsics and image/ do not match"
        )
    return [nearest_rigid(m, f"{path} pose {i}") for i, m in enumerate(values.reshape(-1, 3, 4))]


def read_annotation(path: Path, n_images: int) -> dict[int, list[Polygon]]:
    """Polygons per image index of annotation/index.json (only frames that have polygons)."""
    try:
        data = json.loads(path.read_text())
    except json.JSONDecodeError as exc:
        raise InputError(path, f"not valid JSON ({exc})") from exc
    objects = data.get("objects") or []
    frames = data.get("frames") or []
    if len(frames) > n_images:
        raise InputError(path, f"annotates {len(frames)} frames but the sequence has {n_images} images")
    annotated = {}
    for index, frame in enumerate(frames):
        polygons = (frame or {}).get("polygon") or []
        shapes = []
        for number, poly in enumerate(polygons):
            where = f"frame {index} polygon {number}"
            obj = poly.get("object")
            if not isinstance(obj, int) or not 0 <= obj < len(objects) or not objects[obj]:
                raise InputError(
                    path, f"{where}: object index {obj!r} names no object of the {len(objects)} in 'objects'"
                )
            x, y = poly.get("x") or [], poly.get("y") or []
            if len(x) != len(y):
                raise InputError(path, f"{where}: {len(x)} x but {len(y)} y coordinates")
            shapes.append(
                Polygon(str(objects[obj]["name"]), np.column_stack([x, y]).astype(float) if x else np.zeros((0, 2)))
            )
        if shapes:
            annotated[index] = shapes
    return annotated


def _load(image: Path, depth: Path, size, polygons, mapping, where, margin) -> LoadedFrame:
    color = read_color(image, size)
    depth_mm = decode_depth(read_uint16(depth, size))
    check_depth_measured(depth, depth_mm)
    label = None if polygons is None else rasterise(polygons, mapping, size[0], size[1], where, margin)
    return LoadedFrame(color, depth_mm, label)


def plan(source: str | Path, name: str, classes: ClassSet, options: ReadOptions) -> Plan:
    source = Path(source)
    if not source.is_dir():
        raise InputError(source, "SUN3D sequence folder is missing")
    camera = read_intrinsic_matrix(source / "intrinsics.txt")
    images, image_stamps, image_numbers = list_frames(source / "image", "jpg")
    depths, depth_stamps, _ = list_frames(source / "depth", "png")
    pairs = dict(
        associate(
            image_stamps,
            depth_stamps,
            options.association_tolerance,
            max_unpaired=options.max_unpaired,
            where=source / "depth",
            names=("image", "depth"),
        )
    )
    poses = read_extrinsics(source / "extrinsics", len(images))
    annotation_path = source / "annotation" / "index.json"
    annotated = read_annotation(annotation_path, len(images)) if annotation_path.is_file() else {}
    paired = [i for i in range(len(images)) if i in pairs]
    chosen = [
        paired[k] for k in select_frames(len(paired), options, keep=[paired.index(a) for a in annotated if a in pairs])
    ]
    names = [p.name for i in chosen if i in annotated for p in annotated[i]]
    mapping = class_ids(names, classes, options.unknown_names, annotation_path)
    height, width = read_color(images[0]).shape[:2]
    meta = sequence_meta(name, "sun3d", source, (width, height), camera, classes, color_format_for(".jpg", options))
    frames = []
    for i in chosen:
        polygons = annotated.get(i)
        frames.append(
            SourceFrame(
                frame_id=image_numbers[i],
                timestamp=float(image_stamps[i]),
                load=partial(
                    _load,
                    images[i],
                    depths[pairs[i]],
                    (width, height),
                    polygons,
                    mapping,
                    f"{annotation_path} (frame {i}, {images[i].name})",
                    options.polygon_margin_px,
                ),
                pose=None if poses is None else poses[i],
                keyframe=polygons is not None,
            )
        )
    return Plan(meta, frames)

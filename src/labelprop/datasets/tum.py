"""TUM RGB-D sequences: rgb.txt, depth.txt and groundtruth.txt beside rgb/ and depth/.

The lists hold `timestamp filename` lines; colour and depth are associated one-to-one by
nearest timestamp within a tolerance (TUM's associate.py rule), and each colour frame takes
the ground-truth pose (`timestamp tx ty tz qx qy qz qw`, camera-to-world) nearest in time.
Depth PNGs hold 5000 counts per metre. There are no semantic labels (no keyframes).
"""

from __future__ import annotations

import logging
import re
from functools import partial
from pathlib import Path

import numpy as np

from labelprop.classes import ClassSet
from labelprop.datasets.associate import associate, first_repeat, nearest
from labelprop.datasets.real import (
    LoadedFrame,
    Plan,
    ReadOptions,
    SourceFrame,
    camera_at,
    color_format_for,
    counts_to_mm,
    select_frames,
    sequence_meta,
)
from labelprop.errors import InputError
from labelprop.io import read_color, read_uint16
from labelprop.io.images import check_depth_measured
from labelprop.io.tum_trajectory import read_tum_poses

COUNTS_PER_METRE = 5000.0
# Factory calibration of the three Kinects, from the TUM RGB-D file-format page (colour camera).
INTRINSICS = {
    "freiburg1": (517.3, 516.5, 318.6, 255.3),
    "freiburg2": (520.9, 521.0, 325.1, 249.7),
    "freiburg3": (535.4, 539.2, 320.1, 247.6),
}
DEFAULT_INTRINSICS = (525.0, 525.0, 319.5, 239.5)  # TUM's "ROS default" for unknown sensors


def intrinsics_for(name: str) -> tuple[float, float, float, float]:
    """The calibration of the sensor a sequence name mentions (freiburg1/2/3), else the default."""
    match = re.search(r"freiburg(\d)", name)
    return INTRINSICS.get(f"freiburg{match.group(1)}", DEFAULT_INTRINSICS) if match else DEFAULT_INTRINSICS


def read_list(path: Path) -> tuple[np.ndarray, list[str]]:
    """(timestamps, file names) of rgb.txt / depth.txt."""
    if not path.is_file():
        raise InputError(path, "file list is missing (a TUM sequence has rgb.txt and depth.txt)")
    stamps, names, numbers = [], [], []
    for number, line in enumerate(path.read_text().splitlines(), start=1):
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        fields = line.split()
        if len(fields) < 2:
            raise InputError(path, f"line {number}: expected 'timestamp filename'")
        try:
            stamps.append(float(fields[0]))
        except ValueError as exc:
            raise InputError(path, f"line {number}: timestamp {fields[0]!r} is not a number") from exc
        names.append(fields[1])
        numbers.append(number)
    if not names:
        raise InputError(path, "file list names no frames (empty sequence)")
    repeat = first_repeat(stamps)
    if repeat is not None:
        first, again = repeat
        raise InputError(
            path,
            f"line {numbers[again]}: timestamp {stamps[again]:.6f} repeats line {numbers[first]} "
            f"({names[first]} and {names[again]}): every frame needs its own time; remove the repeated line",
        )
    return np.array(stamps), names


def read_depth(path: Path, size, counts_per_metre: float) -> np.ndarray:
    raw = read_uint16(path, size)
    check_depth_measured(path, raw)
    return counts_to_mm(raw, counts_per_metre)


def _load(color_path: Path, depth_path: Path, size, counts: float) -> LoadedFrame:
    return LoadedFrame(read_color(color_path, size), read_depth(depth_path, size, counts))


def plan(source: str | Path, name: str, classes: ClassSet, options: ReadOptions) -> Plan:
    source = Path(source)
    if not source.is_dir():
        raise InputError(source, "TUM RGB-D sequence folder is missing")
    rgb_stamps, rgb_names = read_list(source / "rgb.txt")
    depth_stamps, depth_names = read_list(source / "depth.txt")
    pairs = associate(
        rgb_stamps,
        depth_stamps,
        options.association_tolerance,
        unique=True,
        max_unpaired=options.max_unpaired,
        where=source / "depth.txt",
        names=("colour (rgb.txt)", "depth (depth.txt)"),
    )
    gt_path = source / "groundtruth.txt"
    poses = None
    if gt_path.is_file():
        gt_stamps, gt_poses = read_tum_poses(gt_path)
        if len(gt_poses) < len(pairs):
            raise InputError(
                gt_path,
                f"holds {len(gt_poses)} poses for {len(pairs)} frames: the trajectory is cut short "
                "(motion capture runs faster than the camera, so it has more poses than frames); "
                "copy the full groundtruth.txt again, or remove it to ingest without poses",
            )
        index, diff = nearest(rgb_stamps[[i for i, _ in pairs]], gt_stamps)
        keep = diff <= options.association_tolerance
        if not keep.any():
            raise InputError(
                gt_path, f"no ground-truth pose lies within {options.association_tolerance} s of any frame"
            )
        if not keep.all():
            logging.getLogger("labelprop").warning(
                "%s: %d of %d frames have no pose within %g s (outside the motion-capture range) and are skipped",
                gt_path,
                int((~keep).sum()),
                keep.size,
                options.association_tolerance,
            )
        poses = {pairs[k][0]: gt_poses[index[k]] for k in np.flatnonzero(keep)}
        pairs = [p for k, p in enumerate(pairs) if keep[k]]
    first = read_color(source / rgb_names[pairs[0][0]])
    height, width = first.shape[:2]
    if options.intrinsics is not None:
        camera = options.intrinsics
    else:
        camera = camera_at(intrinsics_for(name + " " + source.name), width, height)
    counts = float(options.depth_scale or COUNTS_PER_METRE)
    color_format = color_format_for(Path(rgb_names[0]).suffix, options)
    size = (width, height)
    meta = sequence_meta(name, "tum", source, size, camera, classes, color_format, depth_counts_per_metre=counts)
    frames = []
    for k in select_frames(len(pairs), options):
        i, j = pairs[k]
        frames.append(
            SourceFrame(
                frame_id=f"{rgb_stamps[i]:.6f}",
                timestamp=float(rgb_stamps[i]),
                load=partial(_load, source / rgb_names[i], source / depth_names[j], (width, height), counts),
                pose=None if poses is None else poses[i],
            )
        )
    return Plan(meta, frames)

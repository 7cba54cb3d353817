"""ScanNet's `.sens`: one file per scan holding the RGB-D stream, its calibration and the camera
poses, in the layout of ScanNet's SensorData reader (version 4, little-endian):

    header  uint32 version (4); uint64 n and n bytes of sensor name; float32[16] colour
            intrinsics, colour extrinsics, depth intrinsics, depth extrinsics (row-major 4x4);
            int32 colour compression (0 raw, 1 png, 2 jpeg); int32 depth compression (0 raw_ushort,
            1 zlib_ushort, 2 occi_ushort); uint32 colour width, height, depth width, height;
            float32 depth shift (counts per metre); uint64 frame count
    frame   float32[16] camera-to-world; uint64 colour and depth timestamps (microseconds);
            uint64 colour and depth byte counts; those bytes

The source is the .sens file or the scan's folder holding it (scans/<scene>/<scene>.sens).
Depth is registered to colour in ScanNet; colour (1296x968) is resized onto the depth grid
(640x480), so every pixel has its depth, and the store has the depth camera's intrinsics. Poses
go to poses_gt.txt; a pose of -inf (tracking lost) drops its frame with a warning. Every frame is
indexed before one is written: a file cut short stops naming the frame where it ends.
"""

from __future__ import annotations

import logging
import struct
import zlib
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import BinaryIO

import cv2
import numpy as np

from labelprop.classes import ClassSet
from labelprop.datasets.camera_files import nearest_rigid
from labelprop.datasets.real import (
    LoadedFrame,
    Plan,
    ReadOptions,
    SourceFrame,
    color_format_for,
    counts_to_mm,
    recording_files,
    select_frames,
    sequence_meta,
)
from labelprop.errors import InputError
from labelprop.io.images import check_depth_measured, decode_color

VERSION = 4
COLOR_COMPRESSION = {0: "raw", 1: "png", 2: "jpeg"}
DEPTH_COMPRESSION = {0: "raw_ushort", 1: "zlib_ushort", 2: "occi_ushort"}
CALIBRATION = struct.Struct("<64f")  # colour intrinsics, extrinsics, depth intrinsics, extrinsics
LAYOUT = struct.Struct("<iiIIIIfQ")  # compressions, sizes, depth shift, frame count
FRAME = struct.Struct("<16fQQQQ")  # camera-to-world, timestamps, byte counts
CUT_SHORT = "the file is cut short (an interrupted download or copy)"


@dataclass(frozen=True)
class Header:
    sensor: str
    depth_camera: tuple[float, float, float, float]
    color_compression: str
    depth_compression: str
    color_size: tuple[int, int]
    depth_size: tuple[int, int]
    depth_shift: float
    frames: int
    end: int  # byte offset of the first frame


@dataclass(frozen=True)
class Frame:
    index: int
    camera_to_world: np.ndarray
    color_time: int
    color_at: int  # byte offset of the colour bytes; depth follows them
    color_bytes: int
    depth_bytes: int


def _read(f: BinaryIO, size: int, path: Path, where: str) -> bytes:
    data = f.read(size)
    if len(data) < size:
        raise InputError(path, f"ends inside {where}: {CUT_SHORT}; download it again")
    return data


def read_header(f: BinaryIO, path: Path) -> Header:
    (version,) = struct.unpack("<I", _read(f, 4, path, "the header"))
    if version != VERSION:
        raise InputError(path, f"is .sens version {version}; ScanNet's files, which this reader reads, are version 4")
    (length,) = struct.unpack("<Q", _read(f, 8, path, "the header"))
    if length > 4096:
        raise InputError(path, f"sensor name of {length} bytes: not a ScanNet .sens file")
    sensor = _read(f, length, path, "the header").decode("utf-8", "replace")
    calibration = np.array(CALIBRATION.unpack(_read(f, CALIBRATION.size, path, "the header")), dtype=float)
    color_type, depth_type, cw, ch, dw, dh, shift, count = LAYOUT.unpack(_read(f, LAYOUT.size, path, "the header"))
    if color_type not in COLOR_COMPRESSION or depth_type not in DEPTH_COMPRESSION:
        raise InputError(path, f"unknown compression types {color_type}, {depth_type}: not a ScanNet .sens file")
    if DEPTH_COMPRESSION[depth_type] == "occi_ushort":
        raise InputError(
            path,
            "depth is occi_ushort compressed (Occipital's codec), which is not read; ScanNet's scans are zlib_ushort",
        )
    if min(cw, ch, dw, dh) == 0 or not np.isfinite(shift) or shift <= 0:
        raise InputError(path, f"header holds no image size or depth shift ({cw}x{ch}, {dw}x{dh}, {shift})")
    k = calibration[32:48].reshape(4, 4)
    return Header(
        sensor,
        (k[0, 0], k[1, 1], k[0, 2], k[1, 2]),
        COLOR_COMPRESSION[color_type],
        DEPTH_COMPRESSION[depth_type],
        (cw, ch),
        (dw, dh),
        float(shift),
        int(count),
        f.tell(),
    )


def index_frames(f: BinaryIO, path: Path, header: Header, count: int) -> list[Frame]:
    """Where each of the first `count` frames lies, read from the frame headers alone."""
    size = path.stat().st_size
    frames, at = [], header.end
    for index in range(count):
        f.seek(at)
        data = f.read(FRAME.size)
        values = FRAME.unpack(data) if len(data) == FRAME.size else None
        end = at + FRAME.size + (values[18] + values[19] if values else 0)
        if values is None or end > size:
            before = (
                f", or ingest the {index} frames before it "
                f"(dataset.frame_stop={index}; labelprop ingest --limit {index})"
                if index
                else ""
            )
            raise InputError(
                path,
                f"ends inside frame {index} of the {header.frames} its header announces ({size} bytes, frame {index} "
                f"needs {end if values else at + FRAME.size}): {CUT_SHORT}; download it again{before}",
            )
        matrix = np.array(values[:16], dtype=float).reshape(4, 4)
        frames.append(Frame(index, matrix, values[16], at + FRAME.size, values[18], values[19]))
        at = end
    return frames


def decode_depth(data: bytes, header: Header, path: Path, index: int) -> np.ndarray:
    if header.depth_compression == "zlib_ushort":
        try:
            data = zlib.decompress(data)
        except zlib.error as exc:
            raise InputError(path, f"frame {index}: depth cannot be decompressed ({exc}): the file is damaged") from exc
    width, height = header.depth_size
    if len(data) != 2 * width * height:
        raise InputError(path, f"frame {index}: depth holds {len(data)} bytes, not a {width}x{height} uint16 image")
    return np.frombuffer(data, dtype="<u2").reshape(height, width).astype(np.uint16)


def decode_frame_color(data: bytes, header: Header, path: Path, index: int) -> np.ndarray:
    width, height = header.color_size
    if header.color_compression == "raw":
        if len(data) != 3 * width * height:
            raise InputError(path, f"frame {index}: colour holds {len(data)} bytes, not a {width}x{height} RGB image")
        return np.frombuffer(data, dtype=np.uint8).reshape(height, width, 3).copy()
    color = decode_color(data, path, prefix=f"frame {index}: colour ")
    if color.shape[:2] != (height, width):
        raise InputError(
            path, f"frame {index}: colour is {color.shape[1]}x{color.shape[0]}, the header says {width}x{height}"
        )
    return color


def _load(path: Path, header: Header, frame: Frame, counts: float) -> LoadedFrame:
    with open(path, "rb") as f:
        f.seek(frame.color_at)
        color_data = f.read(frame.color_bytes)
        depth_data = f.read(frame.depth_bytes)
    color = decode_frame_color(color_data, header, path, frame.index)
    if header.color_size != header.depth_size:
        color = cv2.resize(color, header.depth_size, interpolation=cv2.INTER_AREA)
    depth = counts_to_mm(decode_depth(depth_data, header, path, frame.index), counts)
    check_depth_measured(
        path,
        depth,
        what=f"frame {frame.index}: depth",
        fix="leave this frame out of the sequence (dataset.frame_start / frame_stop)",
    )
    return LoadedFrame(color, depth)


def plan(source: str | Path, name: str, classes: ClassSet, options: ReadOptions) -> Plan:
    source = Path(source)
    (path,) = recording_files(source, (".sens",), "ScanNet .sens file")
    with open(path, "rb") as f:
        header = read_header(f, path)
        if header.frames == 0:
            raise InputError(path, "holds no frames (empty sequence)")
        chosen = select_frames(header.frames, options)
        frames = index_frames(f, path, header, chosen[-1] + 1 if chosen else 0)
    tracked = [k for k in chosen if np.all(np.isfinite(frames[k].camera_to_world))]
    log = logging.getLogger("labelprop")
    if not tracked:
        log.warning("%s: no frame has a pose (tracking lost throughout): ingested without poses", path)
    elif len(tracked) < len(chosen):
        log.warning(
            "%s: %d of %d frames have no pose (-inf: tracking lost) and are skipped",
            path,
            len(chosen) - len(tracked),
            len(chosen),
        )
        chosen = tracked
    stamps = np.array([frames[k].color_time for k in chosen], dtype=float) * 1e-6
    if stamps.size and (stamps[0] <= 0 or not np.all(np.diff(stamps) > 0)):
        stamps = np.array(chosen, dtype=float) / options.frame_rate  # no usable timestamps in the file
    counts = float(options.depth_scale or header.depth_shift)
    color_format = color_format_for(".jpg" if header.color_compression == "jpeg" else ".png", options)
    meta = sequence_meta(
        name,
        "scannet",
        source,
        header.depth_size,
        header.depth_camera,
        classes,
        color_format,
        sensor=header.sensor,
        depth_counts_per_metre=counts,
    )
    return Plan(
        meta,
        [
            SourceFrame(
                frame_id=f"{k:06d}",
                timestamp=float(stamp),
                load=partial(_load, path, header, frames[k], counts),
                pose=nearest_rigid(frames[k].camera_to_world, path) if tracked else None,
            )
            for k, stamp in zip(chosen, stamps)
        ],
    )

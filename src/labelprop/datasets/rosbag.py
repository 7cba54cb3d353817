"""ROS bags of an RGB-D camera: ROS 1 `.bag` (`rosbag record`, the RealSense Viewer) and ROS 2
`.db3` or `.mcap` (the storage file, or the bag's folder with metadata.yaml), read with rosbags.

Three topics make a sequence:

    colour        sensor_msgs/Image (rgb8, bgr8, rgba8, bgra8, mono8) or CompressedImage (JPEG, PNG)
    depth         sensor_msgs/Image aligned to colour (same pixel grid): 16UC1 or mono16 in
                  `depth_scale` counts per metre (default 1000: millimetres), or 32FC1 in metres
    camera_info   sensor_msgs/CameraInfo of the colour camera: its K gives fx, fy, cx, cy

Each is picked from the bag's topics where one fits (realsense-ros: /camera/color/image_raw,
/camera/aligned_depth_to_color/image_raw, /camera/color/camera_info), else named by
dataset.color_topic, depth_topic, camera_info_topic. Colour and depth are paired one-to-one by
header time, as TUM's streams are (associate.py); a frame is named by its colour time. Depth in
another camera than colour (the Viewer's, realsense-ros without alignment) is refused rather than
used misregistered. The bag has no poses for the store: the workflow estimates them.
"""

from __future__ import annotations

from contextlib import contextmanager
from dataclasses import dataclass
from functools import partial
from pathlib import Path

import numpy as np

from labelprop.classes import ClassSet
from labelprop.datasets.associate import associate, first_repeat
from labelprop.datasets.real import (
    MM_PER_METRE,
    LoadedFrame,
    Plan,
    ReadOptions,
    SourceFrame,
    color_format_for,
    counts_to_mm,
    depth_to_mm,
    recording_files,
    select_frames,
    sequence_meta,
)
from labelprop.errors import InputError
from labelprop.io.images import check_depth_measured, decode_color

IMAGE = "sensor_msgs/msg/Image"
COMPRESSED = "sensor_msgs/msg/CompressedImage"
CAMERA_INFO = "sensor_msgs/msg/CameraInfo"
BAG_SUFFIXES = (".bag", ".db3", ".mcap")
# Words in the names of image topics that are not the colour stream.
NOT_COLOUR = ("depth", "infra", "confidence", "fisheye", "disparity")
# Words naming depth already mapped into the colour camera (realsense-ros, openni).
ALIGNED = ("aligned", "registered")
# encoding -> (channels, conversion of the (H, W, channels) array to RGB)
COLOR_ENCODINGS = {
    "rgb8": (3, lambda a: a),
    "bgr8": (3, lambda a: a[:, :, ::-1]),
    "rgba8": (4, lambda a: a[:, :, :3]),
    "bgra8": (4, lambda a: a[:, :, 2::-1]),
    "mono8": (1, lambda a: np.repeat(a, 3, axis=2)),
}
DEPTH_ENCODINGS = {"16uc1": np.uint16, "mono16": np.uint16, "32fc1": np.float32}


@dataclass(frozen=True)
class Topics:
    color: str
    depth: str
    camera_info: str | None


def bag_paths(source: Path) -> list[Path]:
    """What rosbags opens: a ROS 2 bag folder (metadata.yaml) as it is, else the bag files of
    `source` (several .bag files are the parts of one split ROS 1 recording)."""
    if source.is_dir() and (source / "metadata.yaml").is_file():
        return [source]
    what = "ROS bag (.bag, .db3, .mcap, or a ROS 2 bag folder)"
    return recording_files(source, BAG_SUFFIXES, what, parts=(".bag",))


def _read_errors() -> tuple[type[Exception], ...]:
    from rosbags.highlevel import AnyReaderError
    from rosbags.rosbag1 import ReaderError as Ros1Error
    from rosbags.rosbag2 import ReaderError as Ros2Error

    return AnyReaderError, Ros1Error, Ros2Error


def open_reader(paths: list[Path], where: Path):
    """An open rosbags reader; a file rosbags cannot read is one InputError naming it."""
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    try:
        reader = AnyReader(paths, default_typestore=get_typestore(Stores.ROS2_HUMBLE))
        reader.open()
    except _read_errors() as exc:
        reindex = ", or `rosbag reindex` an interrupted recording" if paths[0].suffix == ".bag" else ""
        raise InputError(
            where, f"cannot be read as a ROS bag ({exc}): it is damaged or cut short; copy it again{reindex}"
        ) from exc
    return reader


@contextmanager
def damaged(where: Path):
    """A message rosbags cannot read (a damaged chunk) as one InputError naming the bag."""
    try:
        yield
    except _read_errors() as exc:
        raise InputError(where, f"a message cannot be read ({exc}): the bag is damaged") from exc


def describe(topics: dict[str, str]) -> str:
    return ", ".join(f"{name} ({kind.replace('/msg/', '/')})" for name, kind in sorted(topics.items())) or "none"


def _named(topics: dict[str, str], name: str, kinds: tuple[str, ...], option: str, where: Path) -> str:
    if topics.get(name) not in kinds:
        raise InputError(
            where,
            f"{option}={name!r} is not a {' or '.join(k.replace('/msg/', '/') for k in kinds)} topic of this bag; "
            f"its topics: {describe(topics)}",
        )
    return name


def _only(candidates: list[str], preferred: tuple[str, ...]) -> list[str]:
    """The candidates whose name has one of the `preferred` words, when there are any."""
    narrowed = [t for t in candidates if any(word in t.lower() for word in preferred)]
    return narrowed if len(candidates) > 1 and narrowed else candidates


def _one(candidates: list[str], what: str, option: str, topics: dict[str, str], where: Path) -> str:
    if len(candidates) == 1:
        return candidates[0]
    if candidates:
        raise InputError(
            where,
            f"holds several {what} topics ({', '.join(candidates)}): name the one to use with "
            f"--{option.replace('_', '-')} (dataset.{option})",
        )
    hint = (
        "record the depth aligned to colour (realsense-ros: align_depth.enable:=true, topic "
        "/camera/aligned_depth_to_color/image_raw), or name the depth topic"
        if option == "depth_topic"
        else f"name the {what} topic"
    )
    raise InputError(
        where,
        f"has no {what} topic; its topics: {describe(topics)}; {hint} with --{option.replace('_', '-')} "
        f"(dataset.{option})",
    )


def shared_prefix(a: str, b: str) -> int:
    """How many leading name components two topics share (/camera/color/image_raw and
    /camera/color/camera_info: 2)."""
    count = 0
    for x, y in zip(a.strip("/").split("/"), b.strip("/").split("/")):
        if x != y:
            break
        count += 1
    return count


def nearest_info(topic: str, infos: list[str]) -> list[str]:
    """The CameraInfo topics nearest `topic` in the name tree (a camera publishes its
    camera_info beside its images)."""
    if not infos:
        return []
    best = max(shared_prefix(topic, info) for info in infos)
    return [info for info in infos if shared_prefix(topic, info) == best]


def pick_topics(topics: dict[str, str], options: ReadOptions, where: Path) -> Topics:
    """The colour, depth and camera_info topics: those named in `options`, else the one topic of
    each kind the bag's names leave (raw images before their /compressed copies, aligned depth
    before depth in the depth camera)."""
    images = [t for t, kind in sorted(topics.items()) if kind in (IMAGE, COMPRESSED)]
    if options.color_topic:
        color = _named(topics, options.color_topic, (IMAGE, COMPRESSED), "color_topic", where)
    else:
        colours = [t for t in images if not any(word in t.lower() for word in NOT_COLOUR)]
        colours = [t for t in colours if not (t.endswith("/compressed") and t[: -len("/compressed")] in colours)]
        color = _one(_only(colours, ("color", "colour", "rgb")), "colour image", "color_topic", topics, where)
    if options.depth_topic:
        depth = _named(topics, options.depth_topic, (IMAGE,), "depth_topic", where)
    else:
        depths = [t for t in images if topics[t] == IMAGE and "depth" in t.lower()]
        depth = _one(_only(depths, ALIGNED), "depth image", "depth_topic", topics, where)
    infos = [t for t, kind in sorted(topics.items()) if kind == CAMERA_INFO]
    if options.camera_info_topic:
        info = _named(topics, options.camera_info_topic, (CAMERA_INFO,), "camera_info_topic", where)
    elif options.intrinsics is not None or not infos:
        info = None
    else:
        info = _one(
            nearest_info(color, infos), "camera_info (of the colour camera)", "camera_info_topic", topics, where
        )
    return Topics(color, depth, info)


def stamp_of(message, bag_time: int) -> float:
    """The sensor's time of a message in seconds (its header), else when the bag received it."""
    stamp = message.header.stamp
    seconds = stamp.sec + stamp.nanosec * 1e-9
    return seconds if seconds > 0 else bag_time * 1e-9


def calibration(message) -> tuple[tuple[float, float, float, float], tuple[int, int]] | None:
    """((fx, fy, cx, cy), (width, height)) of a CameraInfo (K is `K` in ROS 1, `k` in ROS 2), or
    None where K holds no calibration (an uncalibrated camera publishes zeros)."""
    k = np.asarray(message.k if hasattr(message, "k") else message.K, dtype=float)
    if k.size != 9 or not np.all(np.isfinite(k)) or k[0] <= 0 or k[4] <= 0:
        return None
    return (float(k[0]), float(k[4]), float(k[2]), float(k[5])), (int(message.width), int(message.height))


def _pixels(message, dtype, channels: int, where: Path, what: str) -> np.ndarray:
    """The (H, W, channels) array of a sensor_msgs/Image, rows `step` bytes apart."""
    dtype = np.dtype(dtype).newbyteorder(">" if message.is_bigendian else "<")
    height, width, step = int(message.height), int(message.width), int(message.step)
    row = width * channels * dtype.itemsize
    data = np.asarray(message.data, dtype=np.uint8)
    if height == 0 or width == 0 or step < row or data.size < step * height:
        raise InputError(
            where,
            f"{what}: {data.size} bytes do not hold a {width}x{height} {message.encoding} image "
            f"(rows of {step} bytes): the message is damaged",
        )
    rows = np.ascontiguousarray(data[: step * height].reshape(height, step)[:, :row])
    return rows.view(dtype).reshape(height, width, channels).astype(dtype.newbyteorder("="))


def _encoding(message, known: dict, stream: str, where: Path, what: str) -> str:
    encoding = message.encoding.lower()
    if encoding not in known:
        raise InputError(
            where,
            f"{what}: {stream} encoding {message.encoding!r} is not read ({', '.join(known)}): "
            f"name a {stream} topic in one of these with --{stream}-topic",
        )
    return encoding


def color_of(message, kind: str, where: Path, what: str) -> np.ndarray:
    """(H, W, 3) uint8 RGB of a colour Image or CompressedImage."""
    if kind == COMPRESSED:
        return decode_color(bytes(message.data), where, prefix=f"{what}: ")
    channels, to_rgb = COLOR_ENCODINGS[_encoding(message, COLOR_ENCODINGS, "color", where, what)]
    return np.ascontiguousarray(to_rgb(_pixels(message, np.uint8, channels, where, what)))


def depth_of(message, counts_per_metre: float, where: Path, what: str) -> np.ndarray:
    """(H, W) uint16 millimetres of a depth Image (16UC1/mono16 counts, 32FC1 metres), 0 = missing."""
    dtype = DEPTH_ENCODINGS[_encoding(message, DEPTH_ENCODINGS, "depth", where, what)]
    values = _pixels(message, dtype, 1, where, what)[:, :, 0]
    if values.dtype == np.float32:
        return depth_to_mm(values)
    return counts_to_mm(values, counts_per_metre)


class Bag:
    """A bag read by message time while its frames are written. Opening a bag parses its message
    definitions (tens of milliseconds), so it is opened at the first frame and closed after the last."""

    def __init__(self, paths: list[Path], where: Path):
        self.paths, self.where = paths, where
        self._reader = None
        self._connections: dict[str, list] = {}  # topic -> its connections, of the open reader

    def message(self, topic: str, bag_time: int):
        if self._reader is None:
            self._reader = open_reader(self.paths, self.where)
            self._connections = {}
            for connection in self._reader.connections:
                self._connections.setdefault(connection.topic, []).append(connection)
        connections = self._connections.get(topic, [])
        with damaged(self.where):
            for connection, _, raw in self._reader.messages(connections=connections, start=bag_time, stop=bag_time + 1):
                return self._reader.deserialize(raw, connection.msgtype)
        raise InputError(
            self.where, f"{topic}: no message at {bag_time} ns any more: the bag changed while it was read"
        )

    def close(self) -> None:
        if self._reader is not None:
            reader, self._reader = self._reader, None
            reader.close()


@dataclass(frozen=True)
class FrameMessages:
    frame_id: str
    color_time: int  # bag times (ns) of the colour and depth messages
    depth_time: int


def _load(bag: Bag, topics: Topics, color_kind: str, frame: FrameMessages, size, counts: float, last: bool):
    try:
        what = f"frame {frame.frame_id} ({topics.color})"
        color = color_of(bag.message(topics.color, frame.color_time), color_kind, bag.where, what)
        what = f"frame {frame.frame_id} ({topics.depth})"
        depth = depth_of(bag.message(topics.depth, frame.depth_time), counts, bag.where, what)
    finally:
        if last:
            bag.close()
    width, height = size
    for name, image in (("colour", color), ("depth", depth)):
        if image.shape[:2] != (height, width):
            raise InputError(
                bag.where,
                f"frame {frame.frame_id}: {name} is {image.shape[1]}x{image.shape[0]}, the sequence's first "
                f"frame {width}x{height}: the stream changed size during the recording; ingest the part of one "
                "size (dataset.frame_start / frame_stop)",
            )
    check_depth_measured(
        bag.where,
        depth,
        what=f"frame {frame.frame_id}: depth",
        fix="leave this frame out of the sequence (dataset.frame_start / frame_stop; labelprop ingest --start)",
    )
    return LoadedFrame(color, depth)


def _streams(reader, names: tuple[str, str], where: Path) -> dict[str, tuple[np.ndarray, list[int], object]]:
    """Per topic, (sensor times in s, bag times in ns, first message), in one pass over the bag."""
    stamps = {name: [] for name in names}
    times = {name: [] for name in names}
    first = dict.fromkeys(names)
    connections = [c for c in reader.connections if c.topic in names]
    for connection, bag_time, raw in reader.messages(connections=connections):
        message = reader.deserialize(raw, connection.msgtype)
        topic = connection.topic
        first[topic] = message if first[topic] is None else first[topic]
        stamps[topic].append(stamp_of(message, bag_time))
        times[topic].append(bag_time)
    for topic in names:
        repeat = first_repeat(stamps[topic])
        if repeat is not None:
            raise InputError(
                where,
                f"{topic}: messages {repeat[0]} and {repeat[1]} carry the same time {stamps[topic][repeat[1]]:.9f} s: "
                "every frame needs its own time (the topic was recorded twice?)",
            )
    return {topic: (np.array(stamps[topic]), times[topic], first[topic]) for topic in names}


def _cameras(reader, kinds: dict[str, str]) -> dict[str, tuple | None]:
    """The calibration in the first message of every CameraInfo topic."""
    cameras = {}
    for connection in reader.connections:
        if kinds.get(connection.topic) == CAMERA_INFO and connection.topic not in cameras:
            for _, _, raw in reader.messages(connections=[connection]):
                cameras[connection.topic] = calibration(reader.deserialize(raw, connection.msgtype))
                break
    return cameras


def _check_aligned(topics: Topics, cameras: dict[str, tuple], color_size, depth_size, where: Path) -> None:
    """Refuse depth in another camera than colour: its pixels would not see what colour's see.
    Depth's own camera is the CameraInfo topic nearest its name, when that is not colour's."""
    fix = (
        "the depth must be aligned to colour: record the aligned depth (realsense-ros: align_depth.enable:=true, "
        "/camera/aligned_depth_to_color/image_raw) and name it with --depth-topic"
    )
    if depth_size != color_size:
        raise InputError(
            where,
            f"depth {topics.depth} is {depth_size[0]}x{depth_size[1]}, colour {topics.color} "
            f"{color_size[0]}x{color_size[1]}: {fix}",
        )
    near = nearest_info(topics.depth, list(cameras))
    color_camera = cameras.get(topics.camera_info)
    if color_camera is not None and len(near) == 1 and near[0] != topics.camera_info:
        depth_camera = cameras[near[0]]
        if depth_camera is not None and not np.allclose(depth_camera[0], color_camera[0], rtol=1e-3, atol=0.5):
            raise InputError(
                where,
                f"depth {topics.depth} is seen by another camera than colour ({near[0]}: fx fy cx cy "
                f"{list(depth_camera[0])}, {topics.camera_info}: {list(color_camera[0])}): {fix}",
            )


def plan(source: str | Path, name: str, classes: ClassSet, options: ReadOptions) -> Plan:
    source = Path(source)
    paths = bag_paths(source)
    where = paths[0] if len(paths) == 1 else source
    reader = open_reader(paths, where)
    try:
        with damaged(where):
            kinds = {topic: info.msgtype for topic, info in reader.topics.items()}
            topics = pick_topics(kinds, options, where)
            streams = _streams(reader, (topics.color, topics.depth), where)
            cameras = _cameras(reader, kinds)
    finally:
        reader.close()
    color_stamps, color_times, first_color = streams[topics.color]
    depth_stamps, depth_times, first_depth = streams[topics.depth]
    pairs = associate(
        color_stamps,
        depth_stamps,
        options.association_tolerance,
        unique=True,
        max_unpaired=options.max_unpaired,
        where=where,
        names=(f"colour ({topics.color})", f"depth ({topics.depth})"),
    )
    color_kind = kinds[topics.color]
    color = color_of(first_color, color_kind, where, f"the first message of {topics.color}")
    size = (color.shape[1], color.shape[0])
    depth_size = (int(first_depth.width), int(first_depth.height))
    if options.intrinsics is not None:
        camera = tuple(float(v) for v in options.intrinsics)
    elif topics.camera_info is None or topics.camera_info not in cameras:
        raise InputError(
            where,
            f"has no camera_info message of the colour camera (topics: {describe(kinds)}): name its topic with "
            "--camera-info-topic (dataset.camera_info_topic), or give --intrinsics FX FY CX CY (dataset.intrinsics)",
        )
    elif cameras[topics.camera_info] is None:
        raise InputError(
            where,
            f"{topics.camera_info}: K holds no calibration (zeros): calibrate the camera, or give the colour "
            "camera as --intrinsics FX FY CX CY (dataset.intrinsics)",
        )
    else:
        camera, calibrated = cameras[topics.camera_info]
        if calibrated not in ((0, 0), size):
            raise InputError(
                where,
                f"{topics.camera_info} calibrates a {calibrated[0]}x{calibrated[1]} camera but {topics.color} "
                f"is {size[0]}x{size[1]}: name the camera_info of the colour stream with --camera-info-topic",
            )
    _check_aligned(topics, cameras, size, depth_size, where)
    counts = float(options.depth_scale or MM_PER_METRE)
    compressed_jpeg = color_kind == COMPRESSED and "jp" in first_color.format.lower()
    color_format = color_format_for(".jpg" if compressed_jpeg else ".png", options)
    meta = sequence_meta(
        name,
        "rosbag",
        source,
        size,
        camera,
        classes,
        color_format,
        color_topic=topics.color,
        depth_topic=topics.depth,
        camera_info_topic=topics.camera_info,
        depth_counts_per_metre=counts,
    )
    bag = Bag(paths, where)
    chosen = select_frames(len(pairs), options)
    frames = []
    for k in chosen:
        i, j = pairs[k]
        messages = FrameMessages(f"{color_stamps[i]:.6f}", color_times[i], depth_times[j])
        load = partial(_load, bag, topics, color_kind, messages, size, counts, k == chosen[-1])
        frames.append(SourceFrame(frame_id=messages.frame_id, timestamp=float(color_stamps[i]), load=load))
    return Plan(meta, frames)

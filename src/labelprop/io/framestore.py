"""The frame store: one folder per sequence that every stage reads, whatever its source.

    <store>/sequence.json     metadata (SequenceMeta)
    <store>/color/<id>.png|jpg   8-bit RGB
    <store>/depth/<id>.png    uint16 millimetres, 0 = no measurement
    <store>/labels/<id>.png   uint8 class ids of the annotated keyframes (0 = unlabelled)
    <store>/gt/<id>.png       dense ground-truth class ids, where the dataset has them
    <store>/instances/<id>.png  uint16 object instance ids, where the dataset has them
    <store>/poses_gt.txt      camera-to-world poses, TUM format, where known

A store is written whole into a temporary folder and renamed into place (FrameStoreWriter),
so a crash never leaves a half-written sequence behind.
"""

from __future__ import annotations

import json
import re
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path

import numpy as np

from labelprop.errors import InputError
from labelprop.geometry import Intrinsics
from labelprop.io.atomic import atomic_directory
from labelprop.io.images import (
    read_color,
    read_depth_mm,
    read_label,
    read_uint16,
    write_color,
    write_label,
    write_uint16,
)
from labelprop.io.tum_trajectory import check_rigid, read_tum_poses, write_tum_poses

FRAME_ID = re.compile(r"^[A-Za-z0-9_.-]+$")
DEPTH_UNIT = 0.001  # metres per count: depth is always stored in millimetres


def _is_finite_number(value) -> bool:
    try:
        return bool(np.isfinite(float(value)))
    except (TypeError, ValueError):
        return False


CAMERA_KEYS = tuple(f.name for f in fields(Intrinsics))  # sequence.json holds the camera as these flat keys


@dataclass
class SequenceMeta:
    name: str
    dataset: str
    intrinsics: Intrinsics
    class_set: str
    frame_ids: list[str] = field(default_factory=list)
    timestamps: list[float] = field(default_factory=list)
    keyframes: list[str] = field(default_factory=list)
    evaluation_only: list[str] = field(
        default_factory=list
    )  # annotated frames kept out of propagation: they only score
    depth_unit: float = DEPTH_UNIT
    color_format: str = "png"
    has_gt: bool = False
    has_instances: bool = False
    has_poses: bool = False
    extra: dict = field(default_factory=dict)

    @property
    def size(self) -> tuple[int, int]:
        """(width, height) of every image of the sequence."""
        return (self.intrinsics.width, self.intrinsics.height)

    def validate(self, where: Path | str | None = None) -> None:
        """Raise InputError on inconsistent metadata (ids, timestamps, intrinsics, keyframes)."""
        intr = self.intrinsics
        camera = {"fx": intr.fx, "fy": intr.fy, "cx": intr.cx, "cy": intr.cy}
        not_finite = {k: v for k, v in camera.items() if not _is_finite_number(v)}
        if not_finite:
            raise InputError(
                where,
                f"intrinsics must be finite numbers, found {not_finite}: write the camera's calibration "
                "(fx fy cx cy in pixels) or re-ingest the sequence",
            )
        if intr.width <= 0 or intr.height <= 0:
            raise InputError(where, f"image size {intr.width}x{intr.height} is not positive")
        if not (intr.fx > 0 and intr.fy > 0):
            raise InputError(where, f"focal lengths must be positive, found fx={intr.fx} fy={intr.fy}")
        if not (0 <= intr.cx < intr.width and 0 <= intr.cy < intr.height):
            raise InputError(
                where, f"principal point ({intr.cx}, {intr.cy}) lies outside the {intr.width}x{intr.height} image"
            )
        if not self.frame_ids:
            raise InputError(where, "sequence has no frames")
        bad = [f for f in self.frame_ids if not FRAME_ID.match(str(f))]
        if bad:
            raise InputError(where, f"frame ids must be letters, digits, '_', '-' or '.', found {bad[:3]}")
        if len(set(self.frame_ids)) != len(self.frame_ids):
            raise InputError(where, "frame ids are not unique")
        if len(self.timestamps) != len(self.frame_ids):
            raise InputError(where, f"{len(self.timestamps)} timestamps for {len(self.frame_ids)} frames")
        if np.any(np.diff(np.asarray(self.timestamps, dtype=float)) <= 0):
            raise InputError(where, "timestamps must increase strictly with the frame order")
        unknown = sorted(set(self.keyframes) - set(self.frame_ids))
        if unknown:
            raise InputError(where, f"keyframes {unknown[:3]} are not frames of the sequence")
        order = {f: i for i, f in enumerate(self.frame_ids)}
        if [order[k] for k in self.keyframes] != sorted(order[k] for k in self.keyframes):
            raise InputError(where, "keyframes must be listed in frame order")
        not_annotated = [f for f in self.evaluation_only if f not in set(self.keyframes)]
        if not_annotated:
            raise InputError(where, f"evaluation_only frames {not_annotated[:3]} are not annotated keyframes")
        if self.color_format not in ("png", "jpg"):
            raise InputError(where, f"color_format must be png or jpg, found {self.color_format!r}")
        if self.depth_unit != DEPTH_UNIT:
            raise InputError(where, f"depth_unit must be {DEPTH_UNIT} (millimetres), found {self.depth_unit}")

    @classmethod
    def from_json(cls, path: Path) -> "SequenceMeta":
        if not path.is_file():
            raise InputError(
                path, "sequence.json is missing: this folder is not a frame store (ingest the sequence first)"
            )
        try:
            data = json.loads(path.read_text())
        except json.JSONDecodeError as exc:
            raise InputError(path, f"not valid JSON ({exc})") from exc
        known = (set(cls.__dataclass_fields__) - {"intrinsics"}) | set(CAMERA_KEYS)
        unknown = sorted(set(data) - known)
        if unknown:
            raise InputError(path, f"unknown keys {unknown}")
        missing = sorted(k for k in ("name", "dataset", *CAMERA_KEYS, "class_set") if k not in data)
        if missing:
            raise InputError(path, f"missing keys {missing}")
        data["frame_ids"] = [str(f) for f in data.get("frame_ids", [])]
        data["keyframes"] = [str(f) for f in data.get("keyframes", [])]
        data["evaluation_only"] = [str(f) for f in data.get("evaluation_only", [])]
        camera = Intrinsics(**{k: data.pop(k) for k in CAMERA_KEYS})
        meta = cls(intrinsics=camera, **data)
        meta.validate(path)
        return meta

    def to_json(self) -> str:
        """The record with the camera's keys flat in the place of `intrinsics`: the sequence.json
        layout that every frame store has, so reading and re-writing a store changes no byte."""
        data = {}
        for key, value in asdict(self).items():
            if key == "intrinsics":
                data.update(value)
            else:
                data[key] = value
        return json.dumps(data, indent=1) + "\n"


class FrameStore:
    """Read access to one ingested sequence, with every frame checked as it is read."""

    def __init__(self, root: str | Path):
        self.root = Path(root)
        self.meta = SequenceMeta.from_json(self.root / "sequence.json")
        self._poses: dict[str, np.ndarray] | None = None

    # --- metadata -----------------------------------------------------------------
    @property
    def name(self) -> str:
        return self.meta.name

    @property
    def frame_ids(self) -> list[str]:
        return self.meta.frame_ids

    @property
    def keyframes(self) -> list[str]:
        return self.meta.keyframes

    @property
    def intrinsics(self) -> Intrinsics:
        return self.meta.intrinsics

    @property
    def size(self) -> tuple[int, int]:
        return self.meta.size

    def timestamp(self, frame_id: str) -> float:
        return self.meta.timestamps[self.meta.frame_ids.index(frame_id)]

    # --- frames -------------------------------------------------------------------
    def color_path(self, frame_id: str) -> Path:
        return self.root / "color" / f"{frame_id}.{self.meta.color_format}"

    def label_path(self, frame_id: str) -> Path:
        """labels/<id>.png: a keyframe's annotated label map."""
        return self.root / "labels" / f"{frame_id}.png"

    def gt_path(self, frame_id: str) -> Path:
        """gt/<id>.png: a frame's dense ground truth (datasets that have it)."""
        return self.root / "gt" / f"{frame_id}.png"

    def color(self, frame_id: str) -> np.ndarray:
        return read_color(self.color_path(frame_id), self.size)

    def depth_mm(self, frame_id: str) -> np.ndarray:
        return read_depth_mm(self.root / "depth" / f"{frame_id}.png", self.size)

    def depth_m(self, frame_id: str) -> np.ndarray:
        """Depth in metres (float32), 0 where there is no measurement."""
        return self.depth_mm(frame_id).astype(np.float32) * np.float32(self.meta.depth_unit)

    def label(self, frame_id: str) -> np.ndarray:
        """Annotated class ids of a keyframe."""
        if frame_id not in self.meta.keyframes:
            raise KeyError(f"{frame_id} is not an annotated keyframe of {self.name}")
        return read_label(self.label_path(frame_id), self.size)

    def gt(self, frame_id: str) -> np.ndarray:
        """Dense ground-truth class ids (datasets that have them)."""
        if not self.meta.has_gt:
            raise KeyError(f"{self.name} has no dense ground truth")
        return read_label(self.gt_path(frame_id), self.size)

    def instances(self, frame_id: str) -> np.ndarray:
        if not self.meta.has_instances:
            raise KeyError(f"{self.name} has no instance ids")
        return read_uint16(self.root / "instances" / f"{frame_id}.png", self.size)

    def poses_gt(self) -> dict[str, np.ndarray]:
        """Ground-truth camera-to-world pose per frame id."""
        if not self.meta.has_poses:
            raise KeyError(f"{self.name} has no ground-truth poses")
        if self._poses is None:
            path = self.root / "poses_gt.txt"
            stamps, poses = read_tum_poses(path)
            if len(poses) != len(self.frame_ids):
                raise InputError(
                    path,
                    f"{len(poses)} poses for {len(self.frame_ids)} frames: the file needs one pose per frame "
                    "of sequence.json; ingest the sequence again",
                )
            for _stamp, pose in zip(stamps, poses):
                check_rigid(pose, path)
            self._poses = dict(zip(self.frame_ids, poses))
        return self._poses

    def validate(self) -> None:
        """Read every file once: raises InputError on the first missing or malformed one."""
        for frame_id in self.frame_ids:
            self.color(frame_id)
            self.depth_mm(frame_id)
            if self.meta.has_gt:
                self.gt(frame_id)
            if self.meta.has_instances:
                self.instances(frame_id)
        for frame_id in self.keyframes:
            self.label(frame_id)
        if self.meta.has_poses:
            self.poses_gt()


class FrameStoreWriter:
    """Write a sequence into a temporary folder that becomes the frame store on success.

    with FrameStoreWriter(path, meta, palette) as writer:
        for ...: writer.add_frame(frame_id, timestamp, color, depth_mm, ...)
    """

    def __init__(self, root: str | Path, meta: SequenceMeta, palette=None):
        self.root = Path(root)
        self.meta = meta
        self.palette = palette
        self._poses: list[np.ndarray] = []
        self._context = None
        self._tmp: Path | None = None

    def __enter__(self) -> "FrameStoreWriter":
        self._context = atomic_directory(self.root)
        self._tmp = self._context.__enter__()
        for sub in ("color", "depth", "labels"):
            (self._tmp / sub).mkdir()
        self.meta.frame_ids, self.meta.timestamps = [], []
        return self

    def add_frame(
        self,
        frame_id: str,
        timestamp: float,
        color: np.ndarray,
        depth_mm: np.ndarray,
        *,
        label: np.ndarray | None = None,
        gt: np.ndarray | None = None,
        instances: np.ndarray | None = None,
        pose: np.ndarray | None = None,
    ) -> None:
        width, height = self.meta.size
        for what, array in (
            ("color", color),
            ("depth", depth_mm),
            ("label", label),
            ("gt", gt),
            ("instances", instances),
        ):
            if array is not None and array.shape[:2] != (height, width):
                raise InputError(
                    None,
                    f"frame {frame_id}: {what} is {array.shape[1]}x{array.shape[0]}, sequence is {width}x{height}",
                )
        tmp = self._tmp
        write_color(tmp / "color" / f"{frame_id}.{self.meta.color_format}", color)
        write_uint16(tmp / "depth" / f"{frame_id}.png", depth_mm)
        if label is not None:
            write_label(tmp / "labels" / f"{frame_id}.png", label, self.palette)
        if gt is not None:
            (tmp / "gt").mkdir(exist_ok=True)
            write_label(tmp / "gt" / f"{frame_id}.png", gt, self.palette)
        if instances is not None:
            (tmp / "instances").mkdir(exist_ok=True)
            write_uint16(tmp / "instances" / f"{frame_id}.png", instances)
        if pose is not None:
            check_rigid(pose, f"pose of frame {frame_id}")
            self._poses.append(np.asarray(pose, dtype=float))
        self.meta.frame_ids.append(str(frame_id))
        self.meta.timestamps.append(float(timestamp))

    def __exit__(self, exc_type, exc, tb):
        if exc_type is None:
            try:
                self._finish()
            except BaseException as error:
                self._context.__exit__(type(error), error, error.__traceback__)
                raise
        return self._context.__exit__(exc_type, exc, tb)

    def _finish(self) -> None:
        tmp, meta = self._tmp, self.meta
        meta.has_gt = (tmp / "gt").is_dir()
        meta.has_instances = (tmp / "instances").is_dir()
        if self._poses:
            if len(self._poses) != len(meta.frame_ids):
                raise InputError(None, f"{len(self._poses)} poses given for {len(meta.frame_ids)} frames")
            write_tum_poses(tmp / "poses_gt.txt", meta.timestamps, self._poses)
            meta.has_poses = True
        missing = [k for k in meta.keyframes if not (tmp / "labels" / f"{k}.png").is_file()]
        if missing:
            raise InputError(None, f"keyframes {missing[:3]} have no label map")
        meta.validate(self.root / "sequence.json")
        (tmp / "sequence.json").write_text(meta.to_json())

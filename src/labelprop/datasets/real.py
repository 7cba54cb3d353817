"""What every real-dataset reader shares: reading options, frame selection, and the writer.

A reader turns a source folder into a `Plan`: the sequence metadata and one `SourceFrame` per
frame, whose `load()` decodes that frame only when it is written. `write_plan` then streams
the frames into the frame store (atomically, with a progress bar), so memory stays one frame.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Optional, Sequence

import numpy as np
from tqdm import tqdm

from labelprop.classes import ClassSet
from labelprop.errors import InputError
from labelprop.geometry import Intrinsics
from labelprop.io import FrameStoreWriter, SequenceMeta

MM_PER_METRE = 1000.0  # depth counts per metre of millimetres, the store's unit


@dataclass
class ReadOptions:
    """The reader knobs of the dataset config (see labelprop.config.dataset for each)."""

    frame_start: int = 0
    frame_stop: Optional[int] = None
    frame_stride: int = 1
    frame_limit: Optional[int] = None
    association_tolerance: float = 0.02
    max_unpaired: float = 0.05
    unknown_names: str = "warn"
    polygon_margin_px: float = 2.0
    color_format: Optional[str] = None
    frame_rate: float = 30.0
    intrinsics: Optional[Sequence[float]] = None
    depth_scale: Optional[float] = None
    nyu_labeled_mat: Optional[str] = None
    nyu_register_depth: bool = True
    color_topic: Optional[str] = None
    depth_topic: Optional[str] = None
    camera_info_topic: Optional[str] = None

    @classmethod
    def from_config(cls, dataset: dict, spec: dict | None = None) -> "ReadOptions":
        known = set(cls.__dataclass_fields__)
        values = {k: v for k, v in dataset.items() if k in known}
        if spec is not None and spec.get("frames"):
            values["frame_limit"] = int(spec["frames"])
        return cls(**values)

    def __post_init__(self):
        if self.frame_start < 0 or self.frame_stride < 1:
            raise ValueError(
                "frame range needs frame_start >= 0 and frame_stride >= 1, "
                f"found {self.frame_start}, {self.frame_stride}"
            )
        if self.frame_limit is not None and self.frame_limit < 1:
            raise ValueError(f"frame limit must be positive, found {self.frame_limit}")
        if self.intrinsics is not None:
            values = [float(v) for v in self.intrinsics]
            if len(values) != 4 or not np.all(np.isfinite(values)):
                raise ValueError(
                    f"dataset.intrinsics must be four finite numbers [fx, fy, cx, cy], found {list(self.intrinsics)}"
                )
        if self.color_format not in (None, "png", "jpg"):
            raise ValueError(f"color_format must be png, jpg or null (as the source), found {self.color_format!r}")


def select_frames(n: int, options: ReadOptions, keep: Sequence[int] = ()) -> list[int]:
    """Indices of the frames to ingest: start:stop:stride, plus the annotated frames `keep`
    inside that range (annotations are too rare to stride over), cut to the frame limit."""
    stop = n if options.frame_stop is None else min(n, options.frame_stop)
    picked = set(range(options.frame_start, stop, options.frame_stride))
    picked |= {k for k in keep if options.frame_start <= k < stop}
    chosen = sorted(picked)
    if options.frame_limit is not None:
        chosen = chosen[: options.frame_limit]
    return chosen


@dataclass
class LoadedFrame:
    color: np.ndarray  # (H, W, 3) uint8 RGB
    depth_mm: np.ndarray  # (H, W) uint16 millimetres, 0 = missing
    label: Optional[np.ndarray] = None  # keyframe annotation, (H, W) uint8
    gt: Optional[np.ndarray] = None  # dense ground truth, (H, W) uint8


@dataclass
class SourceFrame:
    frame_id: str
    timestamp: float
    load: Callable[[], LoadedFrame]
    pose: Optional[np.ndarray] = None  # 4x4 camera-to-world
    keyframe: bool = False


@dataclass
class Plan:
    meta: SequenceMeta
    frames: list[SourceFrame] = field(default_factory=list)


def sequence_meta(
    name: str,
    dataset: str,
    source: str | Path,
    size: tuple[int, int],
    camera: Sequence[float],
    classes: ClassSet,
    color_format: str,
    **extra,
) -> SequenceMeta:
    """The metadata of a sequence read from `source`: (width, height) images seen by the camera
    (fx, fy, cx, cy), stored as `color_format`.

    Every reader builds its record here, so all store the camera alike (plain floats, whatever
    the calibration held) and record where the frames came from; `extra` adds what is particular
    to one dataset."""
    width, height = size
    fx, fy, cx, cy = (float(v) for v in camera)
    return SequenceMeta(
        name,
        dataset,
        Intrinsics(width, height, fx, fy, cx, cy),
        classes.name,
        color_format=color_format,
        extra={"source": str(source), **extra},
    )


def depth_to_mm(metres: np.ndarray, valid: np.ndarray | None = None) -> np.ndarray:
    """Float metres -> uint16 millimetres (rounded); invalid, non-finite or out-of-range -> 0."""
    metres = np.asarray(metres, dtype=np.float64)
    good = np.isfinite(metres) & (metres > 0) & (metres * MM_PER_METRE < 65535.5)
    if valid is not None:
        good &= valid
    mm = np.zeros(metres.shape, dtype=np.uint16)
    mm[good] = np.round(metres[good] * MM_PER_METRE).astype(np.uint16)
    return mm


def counts_to_mm(raw: np.ndarray, counts_per_metre: float) -> np.ndarray:
    """uint16 depth in `counts_per_metre` -> uint16 millimetres, 0 staying missing (1000 counts
    per metre are millimetres already, returned as they are)."""
    if counts_per_metre == MM_PER_METRE:
        return raw
    return depth_to_mm(raw.astype(np.float64) / counts_per_metre, valid=raw > 0)


def recording_files(source: Path, suffixes: Sequence[str], what: str, parts: Sequence[str] = ()) -> list[Path]:
    """The file of a recording held in one file: `source` itself, or the one file with one of
    `suffixes` in the folder `source`; several only when all have a suffix of `parts` (the parts
    of one split recording, sorted). Resolved, since the suffix says the format and `labelprop
    ingest` reaches the recording through a link of another name."""
    if source.is_file():
        resolved = source.resolve()
        if resolved.suffix.lower() not in suffixes:
            raise InputError(source, f"is not a {what} (expected a {' or '.join(suffixes)} file)")
        return [resolved]
    if not source.is_dir():
        raise InputError(source, f"{what} is missing")
    found = sorted(r for p in source.iterdir() if (r := p.resolve()).suffix.lower() in suffixes and p.is_file())
    if not found:
        held = sorted(p.name for p in source.iterdir() if not p.name.startswith("."))
        listed = ", ".join(held[:10]) + (" ..." if len(held) > 10 else "") if held else "nothing"
        raise InputError(source, f"holds no {' or '.join(suffixes)} file (it holds {listed}): give the {what} itself")
    if len(found) > 1 and not all(p.suffix.lower() in parts for p in found):
        raise InputError(
            source, f"holds several recordings ({', '.join(p.name for p in found)}): give the one to ingest"
        )
    return found


def write_plan(plan: Plan, out_dir: str | Path, palette=None, progress: bool = True, desc: str = "ingest") -> None:
    """Write a planned sequence as a frame store; nothing is left behind when a frame fails."""
    if not plan.frames:
        raise InputError(None, f"sequence {plan.meta.name}: the frame range selects no frames (empty sequence)")
    meta = plan.meta
    meta.keyframes = [f.frame_id for f in plan.frames if f.keyframe]
    with_pose = [f.pose is not None for f in plan.frames]
    if any(with_pose) and not all(with_pose):
        raise InputError(None, f"sequence {meta.name}: {with_pose.count(False)} frames have no pose while others do")
    with FrameStoreWriter(Path(out_dir), meta, palette) as writer:
        for frame in tqdm(plan.frames, desc=desc, unit="frame", disable=not progress):
            loaded = frame.load()
            writer.add_frame(
                frame.frame_id,
                frame.timestamp,
                loaded.color,
                loaded.depth_mm,
                label=loaded.label if frame.keyframe else None,
                gt=loaded.gt,
                pose=frame.pose,
            )


def camera_at(calibration, width: int, height: int, native=(640, 480)) -> tuple[float, float, float, float]:
    """A sensor's (fx, fy, cx, cy), calibrated at `native` size, for images of width x height
    (a sequence stored downscaled keeps a consistent camera)."""
    if (width, height) == tuple(native):
        return tuple(float(v) for v in calibration)
    scaled = Intrinsics(native[0], native[1], *calibration).scaled(width, height)
    return scaled.fx, scaled.fy, scaled.cx, scaled.cy


def color_format_for(source_suffix: str, options: ReadOptions) -> str:
    """Store JPEG sources as JPEG (no PNG blow-up of lossy data), everything else as PNG."""
    if options.color_format:
        return options.color_format
    return "jpg" if source_suffix.lower() in (".jpg", ".jpeg") else "png"

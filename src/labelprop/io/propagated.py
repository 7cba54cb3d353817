"""Propagated-label output format, written and read the same way by every propagation method.

    <dir>/labels/<id>.png      indexed PNG of class ids with the class palette (opens in any viewer / LabelMe tools)
    <dir>/confidence/<id>.png  uint8, round(255 * F(chosen label)); 0 = no evidence
    <dir>/manifest.json        method, variant, params, frames -> source keyframes and evidence coverage

The folder is written under a temporary name and renamed when every frame is done.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np
from PIL import Image
from tqdm import tqdm

from labelprop.errors import InputError
from labelprop.io.artifacts import read_json
from labelprop.io.atomic import atomic_directory
from labelprop.io.images import read_label, write_label


class PropagationWriter:
    """with PropagationWriter(out_dir, info, palette) as out: out.add(frame_id, labels, confidence, details)"""

    def __init__(self, out_dir: str | Path, info: dict, palette):
        self.out_dir = Path(out_dir)
        self.info = dict(info)
        self.palette = palette
        self.frames: dict[str, dict] = {}

    def __enter__(self) -> "PropagationWriter":
        self._context = atomic_directory(self.out_dir)
        self._tmp = self._context.__enter__()
        (self._tmp / "labels").mkdir()
        (self._tmp / "confidence").mkdir()
        return self

    def add(
        self, frame_id: str, labels: np.ndarray, confidence: np.ndarray, details: dict, started: float | None = None
    ) -> None:
        """Write one frame; `details` go to the manifest, with the evidence coverage and, given
        the frame's `started` perf_counter, its seconds."""
        write_label(self._tmp / "labels" / f"{frame_id}.png", labels, self.palette)
        conf = np.clip(np.round(confidence * 255.0), 0, 255).astype(np.uint8)
        Image.fromarray(conf, mode="L").save(self._tmp / "confidence" / f"{frame_id}.png")
        details = {**details, "evidence": round(float(np.mean(confidence > 0)), 4)}
        if started is not None:
            details["seconds"] = round(time.perf_counter() - started, 4)
        self.frames[frame_id] = details

    def mean_seconds(self) -> float:
        seconds = [d["seconds"] for d in self.frames.values() if "seconds" in d]
        return float(np.mean(seconds)) if seconds else 0.0

    def __exit__(self, exc_type, exc, tb):
        if exc_type is None:
            manifest = {**self.info, "frames": self.frames}
            (self._tmp / "manifest.json").write_text(json.dumps(manifest, indent=1) + "\n")
        return self._context.__exit__(exc_type, exc, tb)


class PropagatedLabels:
    """Read a propagation output folder: .frames, .labels(frame_id), .confidence(frame_id)."""

    def __init__(self, directory: str | Path, size: tuple[int, int] | None = None):
        self.root = Path(directory)
        self.manifest = read_json(self.root / "manifest.json", "propagated-label manifest", "propagation stage's")
        self.size = size

    @property
    def frames(self) -> list[str]:
        return list(self.manifest["frames"])

    def labels(self, frame_id: str) -> np.ndarray:
        if frame_id not in self.manifest["frames"]:
            raise InputError(
                self.root, f"frame {frame_id} was not propagated (it is a propagation keyframe or missing)"
            )
        return read_label(self.root / "labels" / f"{frame_id}.png", self.size)

    def confidence(self, frame_id: str) -> np.ndarray:
        return read_label(self.root / "confidence" / f"{frame_id}.png", self.size).astype(np.float32) / 255.0


def write_run(out_dir, info: dict, palette, frames: list[str], label_of, progress: bool = True, desc: str = "") -> dict:
    """A propagation output from a per-frame function: label_of(frame_id) -> (labels, confidence,
    details). For the methods without shared per-sequence state (floors, oracles)."""
    with PropagationWriter(out_dir, info, palette) as writer:
        for frame_id in tqdm(frames, desc=desc, disable=not progress):
            start = time.perf_counter()
            labels, confidence, details = label_of(frame_id)
            writer.add(frame_id, labels, confidence, details, started=start)
    return writer.frames

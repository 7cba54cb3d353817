"""Propagated-label output format, written and read the same way by every propagation method.

    <dir>/labels/<id>.png      indexed PNG of class ids with the class palette (opens in any viewer / LabelMe tools)
    <dir>/confidence/<id>.png  uint8, round(255 * F(chosen label)); 0 = no evidence
    <dir>/evidence/<id>.png    uint8, 255 where a keyframe label reaches the pixel, 0 where the label is a fill
                               (labelprop.propagation.evidence_mask); only for methods that record one
    <dir>/manifest.json        method, variant, params, frames -> source keyframes, evidence coverage and
                               `unlabelled`, the share of the frame without evidence

labels/ holds every pixel's label (Table II scores the filled labels, as the papers do);
`PropagatedLabels.user_labels` gives them as a user gets them, 0 where there is no evidence under
`user_labels.unseen: unlabelled`.

The folder is written under a temporary name and renamed when every frame is done.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np
from tqdm import tqdm

from labelprop.errors import InputError
from labelprop.io.artifacts import read_json
from labelprop.io.atomic import atomic_directory
from labelprop.io.images import read_label, write_grey, write_label

UNSEEN = ("unlabelled", "fill")  # user_labels.unseen: what a user gets where a pixel has no evidence


def masked_labels(labels: np.ndarray, evidence: np.ndarray | None, unseen: str) -> np.ndarray:
    """The labels as a user gets them: 0 where there is no evidence under `unseen: unlabelled`
    (evidence None: the method records none, every pixel keeps its label)."""
    if unseen not in UNSEEN:
        raise ValueError(f"user_labels.unseen must be one of {UNSEEN}, found {unseen!r}")
    if evidence is None or unseen == "fill":
        return labels
    return np.where(evidence, labels, 0).astype(labels.dtype)


def write_confidence(path: str | Path, confidence: np.ndarray) -> None:
    """A confidence map in [0, 1] as the format stores it: 8-bit grey, round(255 * confidence)."""
    write_grey(path, np.clip(np.round(confidence * 255.0), 0, 255).astype(np.uint8))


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
        self,
        frame_id: str,
        labels: np.ndarray,
        confidence: np.ndarray,
        details: dict,
        started: float | None = None,
        evidence: np.ndarray | None = None,
    ) -> None:
        """Write one frame; `details` go to the manifest, with the evidence coverage, given the
        (H, W) bool `evidence` mask the share of the frame without it, and given the frame's
        `started` perf_counter, its seconds."""
        write_label(self._tmp / "labels" / f"{frame_id}.png", labels, self.palette)
        write_confidence(self._tmp / "confidence" / f"{frame_id}.png", confidence)
        details = {**details, "evidence": round(float(np.mean(confidence > 0)), 4)}
        if evidence is not None:
            (self._tmp / "evidence").mkdir(exist_ok=True)
            write_grey(self._tmp / "evidence" / f"{frame_id}.png", np.where(evidence, 255, 0).astype(np.uint8))
            details["unlabelled"] = round(1.0 - float(np.mean(evidence)), 4)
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
    """Read a propagation output folder: .frames, .labels(frame_id) (filled), .confidence(frame_id),
    .evidence(frame_id) and .user_labels(frame_id, unseen) (0 where there is no evidence)."""

    def __init__(self, directory: str | Path, size: tuple[int, int] | None = None):
        self.root = Path(directory)
        self.manifest = read_json(self.root / "manifest.json", "propagated-label manifest", "propagation stage's")
        self.size = size

    @property
    def frames(self) -> list[str]:
        return list(self.manifest["frames"])

    def path(self, kind: str, frame_id: str) -> Path:
        """<dir>/<kind>/<id>.png, kind one of labels, confidence, evidence."""
        return self.root / kind / f"{frame_id}.png"

    def labels(self, frame_id: str) -> np.ndarray:
        if frame_id not in self.manifest["frames"]:
            raise InputError(
                self.root, f"frame {frame_id} was not propagated (it is a propagation keyframe or missing)"
            )
        return read_label(self.path("labels", frame_id), self.size)

    def confidence(self, frame_id: str) -> np.ndarray:
        return read_label(self.path("confidence", frame_id), self.size).astype(np.float32) / 255.0

    def has_evidence(self, frame_id: str) -> bool:
        """Whether the method recorded the frame's evidence mask."""
        return "unlabelled" in self.manifest["frames"].get(frame_id, {})

    def evidence(self, frame_id: str) -> np.ndarray | None:
        """(H, W) bool: the pixels with keyframe evidence; None where the method records none."""
        if not self.has_evidence(frame_id):
            return None
        path = self.path("evidence", frame_id)
        mask = read_label(path, self.size)
        if not np.isin(mask, (0, 255)).all():
            raise InputError(path, "an evidence mask holds 0 and 255 only: rerun the propagation stage")
        return mask > 0

    def unlabelled(self, frame_id: str) -> float | None:
        """The share of the frame without evidence (None where the method records no mask)."""
        return self.manifest["frames"].get(frame_id, {}).get("unlabelled")

    def user_labels(self, frame_id: str, unseen: str = "unlabelled") -> np.ndarray:
        """The labels as a user gets them under `user_labels.unseen` (`masked_labels`)."""
        return masked_labels(self.labels(frame_id), self.evidence(frame_id), unseen)


def write_run(out_dir, info: dict, palette, frames: list[str], label_of, progress: bool = True, desc: str = "") -> dict:
    """A propagation output from a per-frame function: label_of(frame_id) -> (labels, confidence,
    details). For the methods without shared per-sequence state (floors, oracles)."""
    with PropagationWriter(out_dir, info, palette) as writer:
        for frame_id in tqdm(frames, desc=desc, disable=not progress):
            start = time.perf_counter()
            labels, confidence, details = label_of(frame_id)
            writer.add(frame_id, labels, confidence, details, started=start)
    return writer.frames

"""What the review page shows of each frame: the labels of the run (a keyframe's own annotation,
else its propagated labels as a user gets them: 0 where no keyframe evidence reaches, under
`user_labels.unseen: unlabelled`), their confidence, the share left unlabelled, and ground truth where
there is any."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import numpy as np

from labelprop.io import FrameStore
from labelprop.io.propagated import PropagatedLabels


@dataclass
class Layers:
    frame_id: str
    keyframe: bool  # annotated and propagated from
    labels: Optional[np.ndarray]  # (H, W) class ids, None where the run has none
    confidence: Optional[np.ndarray]  # (H, W) in [0, 1]
    truth: Optional[np.ndarray]  # (H, W) class ids, 0 = unknown; dense gt, or a held-out annotation
    unlabelled: Optional[float] = None  # share of the frame without keyframe evidence (propagated frames)

    @property
    def accuracy(self) -> Optional[float]:
        """Share of the ground truth's known pixels the labels get right."""
        if self.truth is None or self.labels is None or not np.any(self.truth > 0):
            return None
        known = self.truth > 0
        return float(np.mean(self.labels[known] == self.truth[known]))


def frame_role(store: FrameStore, propagated: Optional[PropagatedLabels], frame_id: str) -> tuple[bool, bool]:
    """(labelled by the run, annotated) of a frame."""
    return propagated is not None and frame_id in propagated.manifest["frames"], frame_id in store.keyframes


def layer_files(store: FrameStore, propagated: Optional[PropagatedLabels], frame_id: str) -> list[Path]:
    """Every file frame_layers reads for the frame (the review page's cache is keyed by them)."""
    in_run, annotated = frame_role(store, propagated, frame_id)
    files = [store.color_path(frame_id)]
    if in_run:
        files += [propagated.path(kind, frame_id) for kind in ("labels", "confidence")]
        if propagated.has_evidence(frame_id):
            files.append(propagated.path("evidence", frame_id))
    if annotated:
        files.append(store.label_path(frame_id))
    if store.meta.has_gt:
        files.append(store.gt_path(frame_id))
    return files


def frame_layers(
    store: FrameStore, propagated: Optional[PropagatedLabels], frame_id: str, unseen: str = "unlabelled"
) -> Layers:
    """A frame a run propagated takes its labels from the run, under `unseen` (an annotated one
    among them is held out: its annotation is the truth); a propagation keyframe shows its annotation."""
    in_run, annotated = frame_role(store, propagated, frame_id)
    labels = confidence = truth = unlabelled = None
    if in_run:
        labels, confidence = propagated.user_labels(frame_id, unseen), propagated.confidence(frame_id)
        confidence = np.where(labels > 0, confidence, 0.0).astype(np.float32)
        unlabelled = propagated.unlabelled(frame_id)
        if annotated:
            truth = store.label(frame_id)
    elif annotated:
        labels = store.label(frame_id)
        confidence = (labels > 0).astype(np.float32)
    if store.meta.has_gt:
        truth = store.gt(frame_id)
    return Layers(frame_id, annotated and not in_run, labels, confidence, truth, unlabelled)

"""What the review page shows of each frame: the labels of the run (a keyframe's own annotation,
else its propagated labels), their confidence, and ground truth where there is any."""

from __future__ import annotations

from dataclasses import dataclass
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

    @property
    def accuracy(self) -> Optional[float]:
        """Share of the ground truth's known pixels the labels get right."""
        if self.truth is None or self.labels is None or not np.any(self.truth > 0):
            return None
        known = self.truth > 0
        return float(np.mean(self.labels[known] == self.truth[known]))


def frame_layers(store: FrameStore, propagated: Optional[PropagatedLabels], frame_id: str) -> Layers:
    """A frame a run propagated takes its labels from the run (an annotated one among them is
    held out: its annotation is the truth); a propagation keyframe shows its annotation."""
    in_run = propagated is not None and frame_id in propagated.manifest["frames"]
    annotated = frame_id in store.keyframes
    labels = confidence = truth = None
    if in_run:
        labels, confidence = propagated.labels(frame_id), propagated.confidence(frame_id)
        if annotated:
            truth = store.label(frame_id)
    elif annotated:
        labels = store.label(frame_id)
        confidence = (labels > 0).astype(np.float32)
    if store.meta.has_gt:
        truth = store.gt(frame_id)
    return Layers(frame_id, annotated and not in_run, labels, confidence, truth)

"""Paper 1, Fig. 6: test keyframes with their annotation and the predictions of the models
trained on GT, GT+Prop-small and GT+Prop-large."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from labelprop.classes import ClassSet
from labelprop.figures.common import image_grid
from labelprop.io.framestore import FrameStore
from labelprop.io.images import read_label
from labelprop.nets.planned import TRAINSETS

FIG6_MODELS = ("gt", "gt+prop-small", "gt+prop-large")


def pick_keyframes(stores: list[FrameStore], n: int) -> list[tuple[FrameStore, str]]:
    """`n` test keyframes spread over the sequences (round robin, evenly within each)."""
    per_store = [
        [(s, s.keyframes[i]) for i in np.unique(np.linspace(0, len(s.keyframes) - 1, n).round().astype(int))]
        for s in stores
        if s.keyframes
    ]
    picks = []
    while len(picks) < n and any(per_store):
        for queue in per_store:
            if queue and len(picks) < n:
                picks.append(queue.pop(0))
    return picks


def segnet_figure(
    stores: list[FrameStore], predictions: dict[str, str | Path], classes: ClassSet, n_frames: int, path
) -> None:
    """predictions: training-set slug -> folder of <sequence>/<frame_id>.png predicted labels."""
    models = [m for m in FIG6_MODELS if m in predictions]
    rows, labels = [], []
    for store, frame_id in pick_keyframes(stores, n_frames):
        row = [store.color(frame_id), classes.colorize(store.label(frame_id))]
        for model in models:
            row.append(
                classes.colorize(read_label(Path(predictions[model]) / store.name / f"{frame_id}.png", store.size))
            )
        rows.append(row)
        labels.append(f"{store.name} {frame_id}")
    if not rows:
        raise ValueError("no test keyframes to show")
    image_grid(rows, ["RGB", "ground truth", *[TRAINSETS[m] for m in models]], labels, path)

"""Qualitative propagation figure (paper 1, Fig. 4): RGB, ground truth, propagated labels per method."""

from __future__ import annotations

import numpy as np

from labelprop.classes import ClassSet
from labelprop.figures.common import image_grid
from labelprop.io import FrameStore


def pick_frames(evaluate: list[str], propagated: list[str], n: int) -> list[str]:
    """Evaluation keyframes first (the frames the paper shows), then evenly spaced propagated ones."""
    picks = [f for f in evaluate if f in propagated][:n]
    rest = [f for f in propagated if f not in picks]
    if len(picks) < n and rest:
        extra = np.unique(np.linspace(0, len(rest) - 1, n - len(picks)).round().astype(int))
        picks += [rest[i] for i in extra]
    order = {f: i for i, f in enumerate(propagated)}
    return sorted(picks, key=order.get)


def propagation_figure(
    store: FrameStore, classes: ClassSet, runs: dict, evaluate: list[str], n_frames: int, path
) -> None:
    """runs: column title -> PropagatedLabels. Ground truth: dense where the store has it, else the annotation."""
    first = next(iter(runs.values()))
    frames = pick_frames(evaluate, first.frames, n_frames)
    rows = []
    for frame_id in frames:
        gt = (
            store.gt(frame_id)
            if store.meta.has_gt
            else (store.label(frame_id) if frame_id in store.keyframes else np.zeros(store.size[::-1], np.uint8))
        )
        rows.append(
            [store.color(frame_id), classes.colorize(gt)]
            + [classes.colorize(run.labels(frame_id)) for run in runs.values()]
        )
    labels = [f"{f}{' (eval KF)' if f in evaluate else ''}" for f in frames]
    image_grid(rows, ["RGB", "GT", *runs], labels, path)

"""A look at the data: colour, depth, ground truth (or keyframe labels) and instances."""

from __future__ import annotations

import numpy as np

from labelprop.classes import ClassSet
from labelprop.figures.common import colorize_depth, image_grid
from labelprop.io import FrameStore


def instance_colors(instances: np.ndarray) -> np.ndarray:
    """Stable pseudo-random colour per instance id."""
    rng = np.random.default_rng(0)
    table = rng.integers(40, 256, size=(int(instances.max()) + 1, 3), dtype=np.uint8)
    table[0] = 0
    return table[instances]


def frames_figure(store: FrameStore, classes: ClassSet, n_frames: int, path) -> None:
    ids = store.frame_ids
    picks = [ids[i] for i in np.unique(np.linspace(0, len(ids) - 1, max(1, n_frames)).round().astype(int))]
    titles = ["colour", "depth"]
    rows = []
    for frame_id in picks:
        row = [store.color(frame_id), colorize_depth(store.depth_m(frame_id))]
        if store.meta.has_gt:
            row.append(classes.colorize(store.gt(frame_id)))
        elif frame_id in store.keyframes:
            row.append(classes.colorize(store.label(frame_id)))
        else:
            row.append(np.zeros_like(row[0]))
        if store.meta.has_instances:
            row.append(instance_colors(store.instances(frame_id)))
        rows.append(row)
    titles.append("ground truth" if store.meta.has_gt else "keyframe labels")
    if store.meta.has_instances:
        titles.append("instances")
    labels = [f"{f}{' (KF)' if f in store.keyframes else ''}" for f in picks]
    image_grid(rows, titles, labels, path)

"""Paper 2, Fig. 3: the same frames segmented by StreamGBH and by the consistent segmentation,
coloured by segment id (a segment keeps its colour for as long as it keeps its id)."""

from __future__ import annotations

import numpy as np

from labelprop.figures.common import image_grid
from labelprop.figures.input_frames import instance_colors
from labelprop.segmentation.segment_files import SegmentedSequence


def segmentation_figure(store, methods: dict[str, SegmentedSequence], n_frames: int, path) -> None:
    """Columns: frames spread over the sequence; rows: colour, each method, ground-truth instances."""
    picks = np.unique(np.linspace(0, len(store.frame_ids) - 1, max(1, n_frames)).round().astype(int))
    rows = [[store.color(store.frame_ids[k]) for k in picks]]
    labels = ["colour"]
    for name, sequence in methods.items():
        rows.append([instance_colors(sequence.labels[k]) for k in picks])
        labels.append(name)
    if store.meta.has_instances:
        rows.append([instance_colors(store.instances(store.frame_ids[k])) for k in picks])
        labels.append("instances (ground truth)")
    image_grid(rows, [f"frame {store.frame_ids[k]}" for k in picks], labels, path)

"""Floors of Table II: a frame simply copies the annotation of one propagation keyframe.

copy_previous_keyframe takes the last keyframe at or before the frame (the first one for frames
before it), copy_nearest_keyframe the nearest in time (the earlier on a tie). Any method that
uses camera motion or geometry must beat these to be worth its cost.
"""

from __future__ import annotations

import bisect

import numpy as np

from labelprop.errors import InputError
from labelprop.io import FrameStore
from labelprop.propagation.outputs import write_run

FLOOR_METHODS = ("copy_previous_keyframe", "copy_nearest_keyframe")


def floor_source(frame_ids: list[str], propagate: list[str], frame_id: str, method: str) -> str:
    """The propagation keyframe whose annotation `method` copies into `frame_id`."""
    if method not in FLOOR_METHODS:
        raise ValueError(f"floor method must be one of {FLOOR_METHODS}, found {method!r}")
    order = {f: i for i, f in enumerate(frame_ids)}
    positions = sorted(order[k] for k in propagate)
    i = order[frame_id]
    at = bisect.bisect_right(positions, i)
    before = positions[at - 1] if at > 0 else None
    after = positions[at] if at < len(positions) else None
    if method == "copy_previous_keyframe" or after is None:
        return frame_ids[before if before is not None else after]
    if before is None or after - i < i - before:
        return frame_ids[after]
    return frame_ids[before]


def propagate_floor(store: FrameStore, propagate: list[str], method: str, palette, out_dir, targets: list[str],
                    info: dict | None = None, progress: bool = True) -> dict:
    """Write `method`'s labels (a keyframe's annotation, confidence 1 where labelled) for `targets`."""
    if not propagate:
        raise InputError(store.root / "sequence.json", "no propagation keyframe to copy labels from; the split needs at least one")

    def label_of(frame_id):
        source = floor_source(store.frame_ids, propagate, frame_id, method)
        labels = store.label(source)
        return labels, (labels > 0).astype(np.float32), {"keyframes": [source]}

    info = {**(info or {}), "sequence": store.name, "method": method, "propagation_keyframes": list(propagate)}
    return write_run(out_dir, info, palette, targets, label_of, progress, desc=f"{method} {store.name}")

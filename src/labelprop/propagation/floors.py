"""Floors of Table II: a frame simply copies the annotation of one propagation keyframe.

copy_previous_keyframe takes the last keyframe at or before the frame (the first one for frames
before it), copy_nearest_keyframe the nearest in time (the earlier on a tie). Any method that
uses camera motion or geometry must beat these to be worth its cost.
"""

from __future__ import annotations

import numpy as np

from labelprop.io import FrameStore
from labelprop.io.propagated import write_run
from labelprop.propagation.keyframes import propagation_sources

FLOOR_METHODS = ("copy_previous_keyframe", "copy_nearest_keyframe")


def floor_sources(frame_ids: list[str], propagate: list[str], method: str, where=None) -> dict[str, str]:
    """Every frame that is not a propagation keyframe -> the keyframe whose annotation `method`
    copies, from the same nearest-keyframe pairs projection propagates from (`propagation_sources`)."""
    if method not in FLOOR_METHODS:
        raise ValueError(f"floor method must be one of {FLOOR_METHODS}, found {method!r}")
    order = {f: i for i, f in enumerate(frame_ids)}
    chosen = {}
    for frame_id, keyframes in propagation_sources(frame_ids, propagate, where).items():
        i = order[frame_id]
        before = [k for k in keyframes if order[k] < i]
        if method == "copy_previous_keyframe":
            chosen[frame_id] = before[0] if before else keyframes[0]
        else:  # nearest in time, the earlier on a tie (min keeps the first of equals; the earlier comes first)
            chosen[frame_id] = min(keyframes, key=lambda k: abs(order[k] - i))
    return chosen


def floor_source(frame_ids: list[str], propagate: list[str], frame_id: str, method: str) -> str:
    """The propagation keyframe whose annotation `method` copies into one frame."""
    return floor_sources(frame_ids, propagate, method)[frame_id]


def propagate_floor(
    store: FrameStore,
    propagate: list[str],
    method: str,
    palette,
    out_dir,
    targets: list[str],
    info: dict | None = None,
    progress: bool = True,
) -> dict:
    """Write `method`'s labels (a keyframe's annotation, confidence 1 where labelled) for `targets`."""
    sources = floor_sources(store.frame_ids, propagate, method, where=store.root / "sequence.json")

    def label_of(frame_id):
        source = sources[frame_id]
        labels = store.label(source)
        return labels, (labels > 0).astype(np.float32), {"keyframes": [source]}

    info = {**(info or {}), "sequence": store.name, "method": method, "propagation_keyframes": list(propagate)}
    return write_run(out_dir, info, palette, targets, label_of, progress, desc=f"{method} {store.name}")

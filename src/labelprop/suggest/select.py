"""Which frames of a sequence to annotate next: footprints of sampled frames, then the greedy choice."""

from __future__ import annotations

from typing import Callable, Optional

import numpy as np

from labelprop.errors import InputError
from labelprop.io import FrameStore
from labelprop.suggest.footprints import footprints, sampled_frames
from labelprop.suggest.greedy import Pick, greedy_picks


def suggest_frames(
    store: FrameStore,
    poses: dict[str, np.ndarray],
    annotated: list[str],
    budget: int,
    confidence_of: Optional[Callable[[str], Optional[np.ndarray]]] = None,
    max_frames: int = 150,
    voxel_m: float = 0.05,
    pixel_step: int = 8,
    progress: bool = False,
) -> list[Pick]:
    """The `budget` frames (not annotated yet) that most raise the expected share of propagated
    pixels, best first. confidence_of(frame) is a propagation run's (H, W) confidence of a frame
    (None where it has none); without it, what the annotated keyframes see counts as labelled."""
    if budget < 1:
        raise ValueError(f"the budget must be at least one frame, found {budget}")
    missing = [f for f in store.frame_ids if f not in poses]
    if missing:
        raise InputError(
            store.root, f"{len(missing)} frames have no camera pose (first {missing[0]}): estimate the poses first"
        )
    keyset = set(annotated)
    annotated = [f for f in store.frame_ids if f in keyset]
    frames, stride = sampled_frames(store.frame_ids, max_frames, always=annotated)

    def need_of(frame_id: str):
        if frame_id in keyset:
            return np.zeros((store.size[1], store.size[0]))
        confidence = confidence_of(frame_id) if confidence_of is not None else None
        return None if confidence is None else 1.0 - confidence

    prints = footprints(store, poses, frames, stride, need_of, voxel_m, pixel_step, progress)
    return greedy_picks(prints, annotated, budget, known_need=confidence_of is not None)

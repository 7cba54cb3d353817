"""Held-out labels on the propagation keyframes: each is propagated from the other ones.

Calibration must be fitted on annotated frames that are never scored, and the only such frames
are the propagation keyframes. Leave one out: keyframe k is labelled by the same method from
the propagation keyframes without k (propagation takes a frame's labels from its nearest
keyframe before and after it, so only k's two neighbours matter) and compared with k's own
annotation. Evaluation frames are neither sources nor targets here; their annotations are not
read. Interior keyframes are held out when there are any, since like every evaluation frame
they have a source on either side; only a sequence without them falls back to its end keyframes
(labelled from one side). A held-out keyframe's sources lie further apart than an evaluation
frame's, so the fit sees somewhat harder cases than it is applied to (docs/calibration.md).
"""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Callable

import numpy as np

from labelprop.calibration.counts import LEVELS, run_counts
from labelprop.io import FrameStore
from labelprop.io.propagated import PropagatedLabels

# run(propagate, targets, out_dir): one method's propagation output of `targets` from `propagate`
Runner = Callable[[list[str], list[str], Path], object]


def holdout_keyframes(propagate: list[str], interior_at_least: int = 1) -> list[str]:
    """The propagation keyframes to hold out one at a time (in the order given, which is the
    sequence's): the interior ones when there are `interior_at_least` of them, else every one
    when there are at least two (a video's own calibration asks for two: one fold alone cannot
    be scored by a map fitted on the others)."""
    interior = list(propagate[1:-1])
    if interior and len(interior) >= interior_at_least:
        return interior
    return list(propagate) if len(propagate) > 1 else []


def holdout_counts(store: FrameStore, propagate: list[str], run: Runner) -> tuple[np.ndarray, list[str]]:
    """(256, 2) right/wrong counts of the held-out keyframes' labels, and the keyframes held out."""
    per_keyframe = holdout_counts_by_keyframe(store, propagate, run)
    return summed_counts(per_keyframe), list(per_keyframe)


def summed_counts(per_keyframe: dict[str, np.ndarray]) -> np.ndarray:
    """(256, 2) counts of all the held-out keyframes together."""
    total = np.zeros((LEVELS, 2), np.int64)
    for counts in per_keyframe.values():
        total += counts
    return total


def holdout_counts_by_keyframe(
    store: FrameStore, propagate: list[str], run: Runner, interior_at_least: int = 1
) -> dict[str, np.ndarray]:
    """Held-out keyframe -> (256, 2) counts of its labels, propagated from the other keyframes."""
    found = {}
    with tempfile.TemporaryDirectory(prefix="holdout-") as tmp:
        for frame_id in holdout_keyframes(propagate, interior_at_least):
            out = Path(tmp) / frame_id
            run([k for k in propagate if k != frame_id], [frame_id], out)
            found[frame_id] = run_counts(store, PropagatedLabels(out, store.size), [frame_id])
    return found

"""The superpixel oracle of Table II: every superpixel takes the majority true class of its pixels.

It reads the ground truth, so it is a ceiling, not a method: the best any labelling that is
constant on each superpixel can score (paper 1's projection is such a labelling). Without dense
ground truth (real data annotated on keyframes only) it reads the annotations, so it labels only
the annotated frames, which are the frames Table II's keyframes protocol scores.
"""

from __future__ import annotations

import numpy as np

from labelprop.io import FrameStore
from labelprop.io.propagated import write_run


def superpixel_oracle(segments: np.ndarray, reference: np.ndarray, n_classes: int) -> np.ndarray:
    """(H, W) uint8: per superpixel the most frequent class >= 1 of `reference` (0 where it has none;
    ties go to the lower class id)."""
    flat = segments.ravel().astype(np.int64)
    n_sp = int(flat.max()) + 1
    counts = np.bincount(flat * n_classes + reference.ravel().astype(np.int64), minlength=n_sp * n_classes)
    counts = counts.reshape(n_sp, n_classes)
    counts[:, 0] = 0
    majority = np.argmax(counts, axis=1)
    majority[counts.max(axis=1) == 0] = 0
    return majority[segments].astype(np.uint8)


def oracle_frames(store: FrameStore, targets: list[str]) -> list[str]:
    """The targets the oracle can label: every one where the store has dense ground truth, else
    the annotated ones (Table II's evaluation frames; SUN3D-style data annotates keyframes only)."""
    if store.meta.has_gt:
        return list(targets)
    annotated = set(store.keyframes)
    return [f for f in targets if f in annotated]


def propagate_oracle(
    store: FrameStore,
    superpixels,
    n_classes: int,
    palette,
    out_dir,
    targets: list[str],
    info: dict | None = None,
    progress: bool = True,
) -> dict:
    """Write the oracle's labels for `oracle_frames(store, targets)` from the dense ground truth,
    or from the annotations where the store has none (its manifest then says so)."""
    frames = oracle_frames(store, targets)

    def label_of(frame_id):
        reference = store.gt(frame_id) if store.meta.has_gt else store.label(frame_id)
        labels = superpixel_oracle(superpixels[frame_id], reference, n_classes)
        return labels, (labels > 0).astype(np.float32), {}

    info = {**(info or {}), "sequence": store.name, "method": "superpixel_oracle", "oracle": True}
    if not store.meta.has_gt:
        info["reference"] = (
            f"annotations: no dense ground truth, so {len(frames)} of the {len(targets)} target frames "
            "(the annotated ones) are labelled"
        )
    return write_run(out_dir, info, palette, frames, label_of, progress, desc=f"oracle {store.name}")

"""The superpixel oracle of Table II: every superpixel takes the majority true class of its pixels.

It reads the ground truth, so it is a ceiling, not a method: the best any labelling that is
constant on each superpixel can score (paper 1's projection is such a labelling).
"""

from __future__ import annotations

import numpy as np

from labelprop.errors import InputError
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
    """Write the oracle's labels for `targets` from the dense ground truth (annotations where the
    store has none: then only annotated frames can be targets)."""
    annotated = set(store.keyframes)
    if not store.meta.has_gt:
        missing = [f for f in targets if f not in annotated]
        if missing:
            raise InputError(
                store.root / "sequence.json",
                f"the superpixel oracle needs ground truth: frame {missing[0]} "
                "has neither dense ground truth nor an annotation",
            )

    def label_of(frame_id):
        reference = store.gt(frame_id) if store.meta.has_gt else store.label(frame_id)
        labels = superpixel_oracle(superpixels[frame_id], reference, n_classes)
        return labels, (labels > 0).astype(np.float32), {}

    info = {**(info or {}), "sequence": store.name, "method": "superpixel_oracle", "oracle": True}
    return write_run(out_dir, info, palette, targets, label_of, progress, desc=f"oracle {store.name}")

"""On-disk form of a segmented sequence: one compressed .npz per sequence and method.

frame_ids   (N,) str      frame ids of the frame store, in order
labels      (N, H, W) uint32 segment id of every pixel; ids are consistent over time
            (the same id in two frames is the same segment), 0 is never used
origin      (M, 3) uint32 one row per (frame index, segment id, case) present in a frame;
            case 0 = new in this frame, 1 = matched to the previous frame's segment with
            this id, 2 = carried from the previous frame through the 3D transform.
            Cases 1 and 2 are the segments whose id "came from frame t" (semantic transfer).
method      () str        which segmentation made it
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from labelprop.arrays import distinct
from labelprop.errors import InputError
from labelprop.io.artifacts import open_artifact
from labelprop.io.atomic import atomic_savez
from labelprop.segmentation.matching import MATCHED, NEW


@dataclass
class SegmentedSequence:
    method: str
    frame_ids: list[str]
    labels: np.ndarray  # (N, H, W) uint32
    origin: np.ndarray  # (M, 3) uint32: frame index, segment id, case

    def segments(self, index: int) -> tuple[np.ndarray, np.ndarray]:
        """(segment ids, cases) of frame `index`."""
        rows = self.origin[self.origin[:, 0] == index]
        return rows[:, 1], rows[:, 2]

    def inherited(self, index: int) -> np.ndarray:
        """Ids of frame `index` that came from frame index-1 (matched or carried)."""
        ids, cases = self.segments(index)
        return ids[cases != NEW]

    def mean_segments_per_frame(self) -> float:
        return len(self.origin) / max(1, len(self.frame_ids))

    def segments_total(self) -> int:
        """Distinct ids over the whole sequence: the number of supervoxels."""
        return len(np.unique(self.origin[:, 1]))


def origin_from_labels(labels: np.ndarray) -> np.ndarray:
    """Origin table for a segmentation without explicit cases: an id seen in the previous frame
    counts as matched, any other as new."""
    rows, previous = [], np.zeros(0, dtype=np.uint32)
    for index, frame in enumerate(labels):
        ids = distinct(frame)
        cases = np.where(np.isin(ids, previous), MATCHED, NEW)
        rows.append(np.stack([np.full(len(ids), index), ids, cases], axis=1))
        previous = ids
    return np.concatenate(rows).astype(np.uint32)


def write_segments(path: str | Path, sequence: SegmentedSequence) -> None:
    atomic_savez(
        path,
        method=np.array(sequence.method),
        frame_ids=np.array(sequence.frame_ids),
        labels=sequence.labels.astype(np.uint32),
        origin=sequence.origin.astype(np.uint32),
    )


def read_segments(path: str | Path) -> SegmentedSequence:
    with open_artifact(path, "segmentation file", "segmentation") as data:
        missing = {"method", "frame_ids", "labels", "origin"} - set(data.files)
        if missing:
            raise InputError(
                path, f"not a segmentation file: arrays {sorted(missing)} are missing (re-run the segmentation rule)"
            )
        sequence = SegmentedSequence(
            str(data["method"]), [str(f) for f in data["frame_ids"]], data["labels"], data["origin"]
        )
    if sequence.labels.ndim != 3 or len(sequence.labels) != len(sequence.frame_ids):
        raise InputError(
            path, f"labels of shape {sequence.labels.shape} do not match {len(sequence.frame_ids)} frame ids"
        )
    if sequence.origin.ndim != 2 or sequence.origin.shape[1] != 3:
        raise InputError(path, f"origin table must have 3 columns, found shape {sequence.origin.shape}")
    return sequence

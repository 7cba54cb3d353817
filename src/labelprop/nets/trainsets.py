"""Paper 1's five SegNet training sets (Sec. IV-B), built over the training sequences.

GT          the annotated keyframes used for propagation (the split's `propagate` list)
Prop-small  one propagated frame drawn at random (seeded) from each propagation interval,
            i.e. from the frames strictly between two consecutive propagation keyframes
Prop-large  every `every`-th frame of each sequence (frame index % every == 0) that is not a
            propagation keyframe, with its propagated labels
GT+Prop-small, GT+Prop-large   the unions

The Prop sets hold propagated labels only, as in the paper; a propagation keyframe is never
in them, so the unions have no duplicates.
"""

from __future__ import annotations

import zlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from labelprop.errors import InputError
from labelprop.io.framestore import FrameStore
from labelprop.nets.data import Sample


@dataclass
class TrainingSequence:
    store: FrameStore
    propagate: list[str]  # propagation keyframes of the split
    propagated_dir: Path  # a propagation output folder: labels/<frame_id>.png (labelprop.io.propagated)


def propagation_intervals(frame_ids: list[str], keyframes: list[str]) -> list[list[str]]:
    """Non-empty runs of frames strictly between consecutive keyframes."""
    position = {f: i for i, f in enumerate(frame_ids)}
    marks = sorted(position[k] for k in keyframes)
    runs = [frame_ids[a + 1 : b] for a, b in zip(marks[:-1], marks[1:])]
    return [run for run in runs if run]


def _propagated(seq: TrainingSequence, frame_id: str) -> Sample:
    path = Path(seq.propagated_dir) / "labels" / f"{frame_id}.png"
    if not path.is_file():
        raise InputError(
            path,
            f"propagated label of frame {frame_id} of {seq.store.name} is missing; run the propagation "
            "stage for this sequence (propagation.frame_every must divide segnet.sets.prop_large_every)",
        )
    return Sample(str(seq.store.color_path(frame_id)), str(path), seq.store.name, frame_id, "prop")


def _keyframe(store: FrameStore, frame_id: str) -> Sample:
    if frame_id not in store.keyframes:
        raise InputError(
            store.root / "sequence.json",
            f"split keyframe {frame_id} is not an annotated keyframe of {store.name}; re-run the split",
        )
    path = store.root / "labels" / f"{frame_id}.png"
    return Sample(str(store.color_path(frame_id)), str(path), store.name, frame_id, "gt")


def annotated_samples(store: FrameStore) -> list[Sample]:
    """Every annotated frame of a store as a sample: a validation sequence's frames."""
    return [_keyframe(store, k) for k in store.keyframes]


def build_training_sets(sequences: list[TrainingSequence], seed: int, every: int = 5) -> dict[str, list[Sample]]:
    if every < 1:
        raise ValueError(f"prop_large_every must be >= 1, found {every}")
    gt, small, large = [], [], []
    for seq in sequences:
        ids = seq.store.frame_ids
        gt += [_keyframe(seq.store, k) for k in seq.propagate]
        rng = np.random.default_rng([seed, zlib.crc32(seq.store.name.encode())])
        # Prop-small draws from the frames the run labelled (every propagation.frame_every-th)
        labelled_ids = {path.stem for path in (Path(seq.propagated_dir) / "labels").glob("*.png")}
        for run in propagation_intervals(ids, seq.propagate):
            labelled = [f for f in run if f in labelled_ids] or run
            small.append(_propagated(seq, labelled[int(rng.integers(len(labelled)))]))
        keep = set(seq.propagate)
        large += [_propagated(seq, f) for i, f in enumerate(ids) if i % every == 0 and f not in keep]
    return {
        "gt": gt,
        "prop-small": small,
        "prop-large": large,
        "gt+prop-small": gt + small,
        "gt+prop-large": gt + large,
    }


def trainsets_to_json(sets: dict[str, list[Sample]], settings: dict) -> dict:
    return {"settings": settings, "sets": {name: [s.to_dict() for s in samples] for name, samples in sets.items()}}


def trainset_from_json(manifest: dict, name: str, where=None) -> list[Sample]:
    if name not in manifest.get("sets", {}):
        raise InputError(
            where, f"training set {name!r} is not in the manifest (has {sorted(manifest.get('sets', {}))})"
        )
    return [Sample.from_dict(d) for d in manifest["sets"][name]]

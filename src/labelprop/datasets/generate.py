"""Render a synthetic sequence and write it as a frame store, with dense ground truth."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
from tqdm import tqdm

from labelprop.classes import ClassSet
from labelprop.config.dataset import AnnotationConfig
from labelprop.config.structured import structured
from labelprop.datasets.annotation import annotate
from labelprop.datasets.synthetic.render import render_sequence
from labelprop.datasets.synthetic.scene import build_scene
from labelprop.datasets.synthetic.settings import SyntheticSettings
from labelprop.geometry import Intrinsics
from labelprop.io import FrameStore, FrameStoreWriter, SequenceMeta, atomic_directory, write_label
from labelprop.io.links import link_tree


def sequence_seed(dataset_seed: int, sequence_seed: int) -> int:
    """Independent, reproducible seed per (dataset seed, sequence seed) pair."""
    return int(np.random.SeedSequence([dataset_seed, sequence_seed]).generate_state(1)[0])


def keyframe_indices(n_frames: int, n_keyframes: int) -> list[int]:
    """Annotated keyframes spread evenly over the sequence, first and last frame included."""
    if not 1 <= n_keyframes <= n_frames:
        raise ValueError(f"need 1 <= keyframes ({n_keyframes}) <= frames ({n_frames})")
    return sorted(set(np.round(np.linspace(0, n_frames - 1, n_keyframes)).astype(int).tolist()))


def evaluation_frame_indices(n_frames: int, keyframes: list[int], count: int, seed: int) -> list[int]:
    """`count` extra annotated frames that only score (never propagate): one drawn at random from
    each of `count` equal stretches between the first and last keyframe, never a keyframe.

    Drawn apart from the keyframe grid, they let Table II average over many frames at every
    distance from a propagation keyframe while the grid keeps Table I's spacing in seconds.
    """
    if count <= 0:
        return []
    first, last = min(keyframes), max(keyframes)
    edges = np.linspace(first, last, count + 1)
    rng = np.random.default_rng([seed, 11])
    taken = set(keyframes)
    chosen = []
    for low, high in zip(edges[:-1], edges[1:]):
        pool = [i for i in range(int(np.ceil(low)), int(np.floor(high)) + 1) if i not in taken]
        if not pool:
            raise ValueError(
                f"cannot place {count} evaluation frames between keyframes {first} and {last}: too few frames"
            )
        pick = int(rng.choice(pool))
        chosen.append(pick)
        taken.add(pick)
    return sorted(chosen)


def frame_id(index: int) -> str:
    return f"{index:06d}"


class KeyframeAnnotator:
    """The annotation of a synthetic sequence's keyframes and evaluation frames from their ground
    truth, as a LabelMe annotator makes it (dataset.annotation). Frames must be asked in order:
    each annotation draws from its stream, the keyframes' and the evaluation frames' apart, so
    adding evaluation frames leaves the keyframes' annotations as they were."""

    def __init__(self, spec: dict, dataset: dict, classes: ClassSet):
        self.seed = sequence_seed(dataset["seed"], spec["seed"])
        self.keyframes = keyframe_indices(spec["frames"], spec["keyframes"])
        self.held_out = evaluation_frame_indices(
            spec["frames"], self.keyframes, int(spec.get("evaluation_frames") or 0), self.seed
        )
        self.annotation = structured(AnnotationConfig, dataset.get("annotation") or {}, "dataset.annotation")
        self.annotated = set(self.keyframes) | set(self.held_out)
        self.class_names = classes.names
        self._keyframe_stream = self._stream(7)
        self._held_out_stream = self._stream(8)

    def _stream(self, which: int) -> np.random.Generator:
        return np.random.Generator(np.random.PCG64(np.random.SeedSequence([self.seed, self.annotation.seed, which])))

    def label(self, index: int, gt: np.ndarray) -> np.ndarray | None:
        """Frame `index`'s annotation, or None for a frame nobody annotates."""
        if index in self.keyframes:
            return annotate(gt, self.annotation, self.class_names, self._keyframe_stream)
        if index in self.held_out:
            return annotate(gt, self.annotation, self.class_names, self._held_out_stream)
        return None


def write_synthetic_sequence(
    out_dir, spec: dict, dataset: dict, classes: ClassSet, progress: bool = True, annotated: bool = True
) -> None:
    """Render sequence `spec` into a frame store with its ground truth; `annotated=False` leaves
    it without keyframes (the workflow's render rule: `annotate_synthetic_store` adds them, so
    editing dataset.annotation renders nothing again)."""
    settings = SyntheticSettings.from_dict(dataset["render"])
    annotator = KeyframeAnnotator(spec, dataset, classes)
    seed = annotator.seed
    scene = build_scene(seed, settings)
    class_of_instance = classes.lookup_table(scene.instance_classes, where=f"synthetic scene {spec['name']}")
    meta = SequenceMeta(
        name=spec["name"],
        dataset="synthetic",
        intrinsics=Intrinsics(settings.width, settings.height, *settings.intrinsics()),
        class_set=classes.name,
        keyframes=[frame_id(k) for k in sorted(annotator.annotated)] if annotated else [],
        evaluation_only=[frame_id(k) for k in annotator.held_out] if annotated else [],
        extra={"seed": seed, "instance_classes": {str(k): v for k, v in scene.instance_classes.items()}},
    )
    frames = render_sequence(scene, spec["frames"], seed, settings)
    with FrameStoreWriter(Path(out_dir), meta, classes.palette) as writer:
        for frame in tqdm(frames, total=spec["frames"], desc=f"render {spec['name']}", disable=not progress):
            gt = class_of_instance[frame.instances]
            writer.add_frame(
                frame_id(frame.index),
                frame.timestamp,
                frame.color,
                frame.depth_mm,
                label=annotator.label(frame.index, gt) if annotated else None,
                gt=gt,
                instances=frame.instances,
                pose=frame.pose,
            )


def annotate_synthetic_store(frames_dir, out_dir, spec: dict, dataset: dict, classes: ClassSet) -> list[str]:
    """The frame store of rendered frames without keyframes (`write_synthetic_sequence(annotated=
    False)`) with its keyframes annotated from their ground truth: every file of `frames_dir`
    linked, not copied, the label maps added and sequence.json listing them; the same store as
    rendering it annotated. Returns the keyframes."""
    frames = FrameStore(frames_dir)
    annotator = KeyframeAnnotator(spec, dataset, classes)
    meta = replace(
        frames.meta,
        keyframes=[frame_id(k) for k in sorted(annotator.annotated)],
        evaluation_only=[frame_id(k) for k in annotator.held_out],
    )
    with atomic_directory(out_dir) as tmp:
        link_tree(frames.root, tmp)
        (tmp / "sequence.json").unlink()  # the frames' own lists no keyframe
        for index, fid in enumerate(frames.frame_ids):
            if index in annotator.annotated:  # the others' ground truth is not read
                write_label(tmp / "labels" / f"{fid}.png", annotator.label(index, frames.gt(fid)), classes.palette)
        meta.validate(Path(out_dir) / "sequence.json")
        (tmp / "sequence.json").write_text(meta.to_json())
    return meta.keyframes

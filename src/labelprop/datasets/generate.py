"""Render a synthetic sequence and write it as a frame store, with dense ground truth."""

from __future__ import annotations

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
from labelprop.io import FrameStoreWriter, SequenceMeta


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


def write_synthetic_sequence(out_dir, spec: dict, dataset: dict, classes: ClassSet, progress: bool = True) -> None:
    settings = SyntheticSettings.from_dict(dataset["render"])
    seed = sequence_seed(dataset["seed"], spec["seed"])
    scene = build_scene(seed, settings)
    class_of_instance = classes.lookup_table(scene.instance_classes, where=f"synthetic scene {spec['name']}")
    keyframes = keyframe_indices(spec["frames"], spec["keyframes"])
    held_out = evaluation_frame_indices(spec["frames"], keyframes, int(spec.get("evaluation_frames") or 0), seed)
    meta = SequenceMeta(
        name=spec["name"],
        dataset="synthetic",
        intrinsics=Intrinsics(settings.width, settings.height, *settings.intrinsics()),
        class_set=classes.name,
        keyframes=[frame_id(k) for k in sorted(keyframes + held_out)],
        evaluation_only=[frame_id(k) for k in held_out],
        extra={"seed": seed, "instance_classes": {str(k): v for k, v in scene.instance_classes.items()}},
    )
    frames = render_sequence(scene, spec["frames"], seed, settings)
    annotation = structured(AnnotationConfig, dataset.get("annotation") or {}, "dataset.annotation")
    annotator = np.random.Generator(np.random.PCG64(np.random.SeedSequence([seed, annotation.seed, 7])))
    # a separate stream, so adding evaluation frames leaves the keyframes' annotations as they were
    held_out_annotator = np.random.Generator(np.random.PCG64(np.random.SeedSequence([seed, annotation.seed, 8])))
    with FrameStoreWriter(Path(out_dir), meta, classes.palette) as writer:
        for frame in tqdm(frames, total=spec["frames"], desc=f"render {spec['name']}", disable=not progress):
            gt = class_of_instance[frame.instances]
            label = None
            if frame.index in keyframes:
                label = annotate(gt, annotation, classes.names, annotator)
            elif frame.index in held_out:
                label = annotate(gt, annotation, classes.names, held_out_annotator)
            writer.add_frame(
                frame_id(frame.index),
                frame.timestamp,
                frame.color,
                frame.depth_mm,
                label=label,
                gt=gt,
                instances=frame.instances,
                pose=frame.pose,
            )

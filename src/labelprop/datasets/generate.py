"""Render a synthetic sequence and write it as a frame store, with dense ground truth."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from tqdm import tqdm

from labelprop.classes import ClassSet
from labelprop.datasets.annotation import annotate
from labelprop.datasets.synthetic import SyntheticSettings, build_scene, render_sequence
from labelprop.io import FrameStoreWriter, SequenceMeta


def sequence_seed(dataset_seed: int, sequence_seed: int) -> int:
    """Independent, reproducible seed per (dataset seed, sequence seed) pair."""
    return int(np.random.SeedSequence([dataset_seed, sequence_seed]).generate_state(1)[0])


def keyframe_indices(n_frames: int, n_keyframes: int) -> list[int]:
    """Annotated keyframes spread evenly over the sequence, first and last frame included."""
    if not 1 <= n_keyframes <= n_frames:
        raise ValueError(f"need 1 <= keyframes ({n_keyframes}) <= frames ({n_frames})")
    return sorted(set(np.round(np.linspace(0, n_frames - 1, n_keyframes)).astype(int).tolist()))


def frame_id(index: int) -> str:
    return f"{index:06d}"


def write_synthetic_sequence(out_dir, spec: dict, dataset: dict, classes: ClassSet, progress: bool = True) -> None:
    settings = SyntheticSettings.from_dict(dataset["render"])
    seed = sequence_seed(dataset["seed"], spec["seed"])
    scene = build_scene(seed, settings)
    class_of_instance = classes.lookup_table(scene.instance_classes, where=f"synthetic scene {spec['name']}")
    keyframes = keyframe_indices(spec["frames"], spec["keyframes"])
    fx, fy, cx, cy = settings.intrinsics()
    meta = SequenceMeta(
        name=spec["name"], dataset="synthetic", width=settings.width, height=settings.height,
        fx=fx, fy=fy, cx=cx, cy=cy, class_set=classes.name,
        keyframes=[frame_id(k) for k in keyframes],
        extra={"seed": seed, "instance_classes": {str(k): v for k, v in scene.instance_classes.items()}},
    )
    frames = render_sequence(scene, spec["frames"], seed, settings)
    annotation = dict(dataset.get("annotation") or {})
    annotator = np.random.Generator(np.random.PCG64(np.random.SeedSequence([seed, annotation.get("seed", 0), 7])))
    with FrameStoreWriter(Path(out_dir), meta, classes.palette) as writer:
        for frame in tqdm(frames, total=spec["frames"], desc=f"render {spec['name']}", disable=not progress):
            gt = class_of_instance[frame.instances]
            label = annotate(gt, annotation, classes.names, annotator) if frame.index in keyframes else None
            writer.add_frame(
                frame_id(frame.index), frame.timestamp, frame.color, frame.depth_mm,
                label=label, gt=gt, instances=frame.instances, pose=frame.pose,
            )

"""The annotation budget curve's measurement on one sequence: accuracy of the labelled video
against the number of annotated keyframes, keyframes chosen by uniform spacing or by
`suggest_frames`.

Each point is scored as Table II's dense protocol scores a run (labelprop.propagation.keyframes.
scored_frames): every `every`-th frame of the sequence that is not one of the point's keyframes,
against the dense ground truth of synthetic data. (Scoring a keyframe by its own annotation would
count the unlabelled band a person leaves along class borders against whichever strategy
happens to pick scored frames.)
Any frame may become a keyframe, so its annotation is made as the dataset makes its own: from
the ground truth, in the dataset.annotation style (labelprop.datasets.annotation), with a
random stream of its own per frame so that a frame gets the same annotation in every strategy.
"""

from __future__ import annotations

import tempfile
import zlib
from pathlib import Path
from typing import Mapping

import numpy as np

from labelprop.config.dataset import AnnotationConfig
from labelprop.config.structured import structured
from labelprop.datasets.annotation import annotate
from labelprop.errors import InputError
from labelprop.io import FrameStore
from labelprop.io.propagated import PropagatedLabels
from labelprop.metrics import confusion_matrix
from labelprop.propagation.config_groups import PropagationSettings
from labelprop.propagation.keyframes import scored_frames
from labelprop.propagation.propagate import propagate_projection
from labelprop.propagation.table2_runs import OURS
from labelprop.suggest.select import suggest_frames

STRATEGIES = ("uniform", "suggested")


def uniform_keyframes(frame_ids: list[str], n: int) -> list[str]:
    """n frames evenly spaced, each in the middle of its n-th of the sequence (the strongest
    fixed spacing: no keyframe wastes half its reach beyond the first or last frame)."""
    count = len(frame_ids)
    return [frame_ids[int((i + 0.5) * count / n)] for i in range(min(n, count))]


class AnnotatedFrames:
    """The store, with annotations of `keyframes` made from its ground truth (what propagation
    reads through .label); every other attribute is the store's own."""

    def __init__(
        self, store: FrameStore, keyframes: list[str], annotation: AnnotationConfig | Mapping, class_names, seed: int
    ):
        self._store = store
        self._keyframes = set(keyframes)
        self._annotation = structured(AnnotationConfig, annotation, "dataset.annotation")
        self._names = list(class_names)
        self._seed = [int(seed), zlib.crc32(store.name.encode())]
        self._labels: dict[str, np.ndarray] = {}

    def __getattr__(self, name):
        return getattr(self._store, name)

    def label(self, frame_id: str) -> np.ndarray:
        if frame_id not in self._keyframes:
            raise KeyError(f"frame {frame_id} is not one of this budget point's keyframes")
        if frame_id not in self._labels:
            rng = np.random.default_rng([*self._seed, self._store.frame_ids.index(frame_id)])
            self._labels[frame_id] = annotate(self._store.gt(frame_id), self._annotation, self._names, rng)
        return self._labels[frame_id]


def keyframe_choices(strategy: str, store: FrameStore, poses: dict, budgets: list[int]) -> dict[int, list[str]]:
    """budget -> keyframes in sequence order. Suggested ones are the first n greedy picks from
    nothing annotated (the greedy order does not depend on the budget); fewer where nothing
    more is worth annotating."""
    if strategy == "uniform":
        return {n: uniform_keyframes(store.frame_ids, n) for n in budgets}
    if strategy != "suggested":
        raise ValueError(f"keyframe strategy must be one of {STRATEGIES}, found {strategy!r}")
    picks = [p.frame_id for p in suggest_frames(store, poses, [], max(budgets))]
    order = {f: i for i, f in enumerate(store.frame_ids)}
    return {n: sorted(picks[:n], key=order.get) for n in budgets}


def budget_points(
    store: FrameStore,
    strategy: str,
    budgets: list[int],
    poses: dict,
    superpixels,
    settings: PropagationSettings,
    palette,
    annotation: AnnotationConfig | Mapping,
    class_names,
    every: int,
    method: str = OURS,
) -> list[dict]:
    """One {budget, keyframes, frames, confusions} per budget: per-frame (C, C) confusions of
    `method`'s propagated labels (ours by default; `settings`: the groups it reads) against the
    ground truth on the scored frames (a budget whose keyframes take every scored frame has no
    point). The keyframes are annotated from the ground truth in the style of `annotation`, drawn
    with its seed."""
    if not store.meta.has_gt:
        raise InputError(
            store.root, "the annotation budget curve needs dense ground truth on every frame (synthetic data)"
        )
    annotation = structured(AnnotationConfig, annotation, "dataset.annotation")
    n_classes = len(palette)
    points = []
    for budget, keyframes in keyframe_choices(strategy, store, poses, budgets).items():
        view = AnnotatedFrames(store, keyframes, annotation, class_names, annotation.seed)
        scored = scored_frames(store.frame_ids, keyframes, [], every)
        if not scored:
            continue  # the keyframes took every scored frame (a very short sequence): no point to score
        with tempfile.TemporaryDirectory(prefix="budget-") as tmp:
            out = Path(tmp) / "run"
            propagate_projection(
                view,
                keyframes,
                poses,
                superpixels,
                settings,
                palette,
                out,
                progress=False,
                targets=scored,
                method=method,
            )
            propagated = PropagatedLabels(out, store.size)
            confusions = [confusion_matrix(store.gt(f), propagated.labels(f), n_classes) for f in scored]
        points.append({"budget": budget, "keyframes": keyframes, "frames": scored, "confusions": np.stack(confusions)})
    return points

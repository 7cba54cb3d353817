"""Which segments train a scene's classifier and which frames test it (Table 2).

leave_one_scene_out (default on the synthetic scenes): a scene's SVM trains on every
`stride`-th frame of the *other* mapping scenes, labelled by their dense ground truth (by their
keyframe annotations where a store has none), and is tested on every frame of the scene: no
frame of the room being mapped is seen in training, as NYU's test scenes are not in its 795
training images. With a single scene this falls back to `keyframes`.

keyframes: trains on the annotated keyframes of every mapping scene (the held-out scene's own
included) and tests on the frames that are not keyframes.

nyu_labelled (paper 2's protocol, needs the real labelled set): one SVM trains on NYU Depth v2's
795 training images (labelprop.semantics.nyu_labelled), Table 2 scores it on the 654 test
images, and it labels every frame of every mapping scene, none of which it has seen.
"""

from __future__ import annotations

import numpy as np

from labelprop.errors import InputError
from labelprop.semantics.sequence import SequenceFeatures

PROTOCOLS = ("leave_one_scene_out", "keyframes", "nyu_labelled")


def effective_protocol(protocol: str, n_scenes: int) -> str:
    if protocol not in PROTOCOLS:
        raise InputError(None, f"mapping.classifier.protocol must be one of {PROTOCOLS}, found {protocol!r}")
    return "keyframes" if protocol == "leave_one_scene_out" and n_scenes < 2 else protocol


def training_set(
    scenes: dict[str, SequenceFeatures], held_out: str, protocol: str, stride: int
) -> tuple[np.ndarray, np.ndarray]:
    """(features, class labels) of the independent segments that train `held_out`'s classifier."""
    protocol = effective_protocol(protocol, len(scenes))
    features, labels = [], []
    for name, data in scenes.items():
        table = data.tables["independent"]
        if protocol == "leave_one_scene_out":
            if name == held_out:
                continue
            use = table.frame % max(1, stride) == 0
            label = np.where(table.gt >= 0, table.gt, table.key)
        else:
            use = table.key > 0
            label = table.key
        features.append(table.features[use])
        labels.append(label[use])
    return np.concatenate(features), np.concatenate(labels)


def test_frames(n_frames: int, keyframes: list[int], protocol: str, n_scenes: int) -> list[int]:
    """Frame indices of a scene on which Table 2 scores its classifier."""
    if effective_protocol(protocol, n_scenes) in ("leave_one_scene_out", "nyu_labelled"):
        return list(range(n_frames))
    keys = set(keyframes)
    return [k for k in range(n_frames) if k not in keys]

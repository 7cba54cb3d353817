"""Projection propagation of a whole sequence (paper 1, III-B), written as propagated labels."""

from __future__ import annotations

import logging
import time

import numpy as np
from tqdm import tqdm

from labelprop.errors import InputError
from labelprop.io import FrameStore
from labelprop.propagation.decode import decode_labels
from labelprop.propagation.keyframes import propagation_sources
from labelprop.propagation.outputs import PropagationWriter
from labelprop.propagation.projection import keyframe_cloud, keyframe_fractions
from labelprop.propagation.votes import average_scores

log = logging.getLogger("labelprop")


def keyframe_label(store: FrameStore, frame_id: str, n_classes: int) -> np.ndarray:
    """A propagation keyframe's annotation, checked against the image size and the class set."""
    labels = store.label(frame_id)  # InputError names labels/<id>.png if its size differs from colour
    if labels.size and int(labels.max()) >= n_classes:
        raise InputError(store.root / "labels" / f"{frame_id}.png", f"keyframe {frame_id}: class id {int(labels.max())} is outside the class set (0..{n_classes - 1})")
    return labels


def propagate_projection(
    store: FrameStore,
    propagate: list[str],
    poses: dict[str, np.ndarray],
    superpixels,
    params: dict,
    palette,
    out_dir,
    info: dict | None = None,
    poses_path=None,
    progress: bool = True,
    targets: list[str] | None = None,
) -> dict:
    """Propagate the `propagate` keyframes' labels into every other frame of `store`, or only
    into `targets` (`keyframes.scored_frames`).

    poses: frame id -> camera-to-world; superpixels: frame id -> (H, W) ids (SuperpixelMaps).
    Returns the manifest's per-frame details.
    """
    sources = propagation_sources(store.frame_ids, propagate, where=store.root / "sequence.json")
    if targets is not None:
        wanted = set(targets)
        sources = {frame_id: keyframes for frame_id, keyframes in sources.items() if frame_id in wanted}
    needed = sorted(set(propagate) | set(sources), key=store.frame_ids.index)
    for frame_id in needed:
        if frame_id not in poses:
            role = "keyframe" if frame_id in propagate else "frame"
            raise InputError(poses_path, f"no pose for {role} {frame_id} of {store.name}; the trajectory must cover every frame (rerun the poses stage)")
    n_classes = len(palette)
    intr = store.intrinsics
    clouds: dict[str, object] = {}
    info = {**(info or {}), "sequence": store.name, "propagation_keyframes": list(propagate), "params": params}
    with PropagationWriter(out_dir, info, palette) as writer:
        for frame_id, keyframes in tqdm(sources.items(), desc=f"propagate {store.name}", disable=not progress):
            start = time.perf_counter()
            for stale in set(clouds) - set(keyframes):
                del clouds[stale]
            for kf in keyframes:
                if kf not in clouds:
                    clouds[kf] = keyframe_cloud(kf, store.depth_m(kf), keyframe_label(store, kf, n_classes), poses[kf], intr)
            segments = superpixels[frame_id]
            depth = store.depth_m(frame_id)
            scores = average_scores([keyframe_fractions(clouds[kf], poses[frame_id], depth, segments, intr, params, n_classes) for kf in keyframes])
            labels, confidence = decode_labels(scores, segments, params)
            writer.add(frame_id, labels, confidence, {"keyframes": keyframes}, started=start)
    log.info("%s: %d frames propagated, %.3f s per frame", store.name, len(writer.frames), writer.mean_seconds())
    return writer.frames

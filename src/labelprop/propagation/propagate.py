"""Projection propagation of a whole sequence (paper 1, III-B), written as propagated labels.

Every projection method shares the per-frame work (keyframe clouds projected into the frame)
and differs only in how the votes become labels (PROJECTION_METHODS):

    projection          superpixel fractions F + the default CRF decode (labelprop.propagation.decode)
    projection_paper    F + alpha-expansion over every class to convergence (the paper's decode)
    projection_votes    each pixel's own votes, no superpixels, no CRF (pixels without a vote: 0)
    projection_refined  F + the pixels' votes + a contrast-sensitive Potts term, from keyframe
                        clouds whose depth holes are filled (labelprop.propagation.depth_fill)
    projection_every_keyframe
                        projection_refined's decode of the evidence of the two nearest keyframes
                        and of the other keyframes that weigh most, each weighted by time and
                        viewing angle (labelprop.propagation.every_keyframe)
"""

from __future__ import annotations

import logging
import time

import numpy as np
from tqdm import tqdm

from labelprop.errors import InputError
from labelprop.io import FrameStore
from labelprop.io.propagated import PropagationWriter
from labelprop.propagation.config_groups import PropagationSettings
from labelprop.propagation.decode import decode_labels, decode_paper, decode_refined, labelling_energy
from labelprop.propagation.depth_fill import fill_depth_holes
from labelprop.propagation.every_keyframe import CloudCache, chosen_keyframes
from labelprop.propagation.evidence_mask import evidence_mask, reached_pixels
from labelprop.propagation.keyframes import propagation_sources
from labelprop.propagation.pixel_votes import pixel_vote_fractions, winning_votes
from labelprop.propagation.projection import keyframe_cloud, project_votes, votes_fractions
from labelprop.propagation.votes import average_scores, weighted_average_scores

log = logging.getLogger("labelprop")

PROJECTION_METHODS = (
    "projection",
    "projection_paper",
    "projection_votes",
    "projection_refined",
    "projection_every_keyframe",
)
EVERY_KEYFRAME = "projection_every_keyframe"  # the method whose frames read keyframes beyond their two nearest
FILLED_DEPTH = ("projection_refined", EVERY_KEYFRAME)  # the methods reading projection_refined's settings


def keyframe_label(store: FrameStore, frame_id: str, n_classes: int) -> np.ndarray:
    """A propagation keyframe's annotation, checked against the image size and the class set."""
    labels = store.label(frame_id)  # InputError names labels/<id>.png if its size differs from colour
    if labels.size and int(labels.max()) >= n_classes:
        raise InputError(
            store.root / "labels" / f"{frame_id}.png",
            f"keyframe {frame_id}: class id {int(labels.max())} is outside the class set (0..{n_classes - 1})",
        )
    return labels


def propagate_projection(
    store: FrameStore,
    propagate: list[str],
    poses: dict[str, np.ndarray],
    superpixels,
    settings: PropagationSettings,
    palette,
    out_dir,
    info: dict | None = None,
    poses_path=None,
    progress: bool = True,
    targets: list[str] | None = None,
    method: str = "projection",
) -> dict:
    """Propagate the `propagate` keyframes' labels into every other frame of `store`, or only
    into `targets` (`keyframes.scored_frames`), by one of PROJECTION_METHODS.

    poses: frame id -> camera-to-world; superpixels: frame id -> (H, W) ids (SuperpixelMaps;
    None for projection_votes); settings: the groups `method` reads (settings.GROUPS_READ).
    Returns the manifest's per-frame details.
    """
    if method not in PROJECTION_METHODS:
        raise ValueError(f"projection method must be one of {PROJECTION_METHODS}, found {method!r}")
    sources = propagation_sources(store.frame_ids, propagate, where=store.root / "sequence.json")
    if targets is not None:
        wanted = set(targets)
        sources = {frame_id: keyframes for frame_id, keyframes in sources.items() if frame_id in wanted}
    needed = sorted(set(propagate) | set(sources), key=store.frame_ids.index)
    for frame_id in needed:
        if frame_id not in poses:
            role = "keyframe" if frame_id in propagate else "frame"
            raise InputError(
                poses_path,
                f"no pose for {role} {frame_id} of {store.name}; "
                "the trajectory must cover every frame (rerun the poses stage)",
            )
    n_classes = len(palette)
    intr = store.intrinsics
    fill_holes = method in FILLED_DEPTH and settings.projection_refined.fill_depth_holes
    position = {f: i for i, f in enumerate(store.frame_ids)}

    def build_cloud(kf: str):
        depth = store.depth_m(kf)
        if fill_holes:
            depth = fill_depth_holes(depth)
        return keyframe_cloud(kf, depth, keyframe_label(store, kf, n_classes), poses[kf], intr)

    every = method == EVERY_KEYFRAME
    clouds = CloudCache(3 * settings.every_keyframe.max_keyframes if every else 2, build_cloud)
    info = {
        **(info or {}),
        "sequence": store.name,
        "propagation_keyframes": list(propagate),
        "params": settings.groups(),
    }
    with PropagationWriter(out_dir, info, palette) as writer:
        for frame_id, keyframes in tqdm(sources.items(), desc=f"propagate {store.name}", disable=not progress):
            start = time.perf_counter()
            if every:
                read = chosen_keyframes(frame_id, keyframes, propagate, position, poses, settings.every_keyframe)
            else:
                read = [(kf, None) for kf in sorted(keyframes, key=lambda kf: abs(position[kf] - position[frame_id]))]
            depth = store.depth_m(frame_id)
            votes = [project_votes(clouds.get(kf), poses[frame_id], depth, intr, settings.projection) for kf, _ in read]
            weights = [w for _, w in read] if every else None
            labels, confidence, evidence, details = decode_frame(
                method, votes, superpixels, store, frame_id, settings, n_classes, weights, len(keyframes)
            )
            sources_read = {"keyframes": keyframes}
            if every:
                sources_read["weights"] = {kf: round(w, 4) for kf, w in read}
            writer.add(frame_id, labels, confidence, {**sources_read, **details}, started=start, evidence=evidence)
    log.info("%s: %d frames propagated, %.3f s per frame", store.name, len(writer.frames), writer.mean_seconds())
    return writer.frames


def decode_frame(
    method: str,
    votes: list,
    superpixels,
    store: FrameStore,
    frame_id: str,
    settings: PropagationSettings,
    n_classes: int,
    weights: list[float] | None = None,
    n_nearest: int = 0,
):
    """(labels, confidence, evidence mask, manifest details) of one frame from its keyframes'
    projected votes, nearest keyframe first (it wins ties of projection_votes). The mask: the
    pixels the votes reach (labelprop.propagation.evidence_mask), by the superpixels where the method has them.
    weights: one per keyframe, projection_every_keyframe's (labelprop.propagation.every_keyframe),
    whose first `n_nearest` are the frame's nearest keyframes."""
    height, width = store.size[1], store.size[0]
    reached = reached_pixels(votes, (height, width))
    if method == "projection_votes":
        fractions = pixel_vote_fractions(votes, height * width, n_classes)
        nearest = pixel_vote_fractions(votes[:1], height * width, n_classes) if len(votes) > 1 else None
        labels = winning_votes(fractions, nearest)
        confidence = np.take_along_axis(fractions, labels[:, None], axis=1)[:, 0] * (labels > 0)
        evidence = evidence_mask(reached, None, settings.evidence)
        return (
            labels.reshape(height, width).astype(np.uint8),
            confidence.reshape(height, width).astype(np.float32),
            evidence,
            {},
        )
    segments = superpixels[frame_id]
    evidence = evidence_mask(reached, segments, settings.evidence)
    per_keyframe = [votes_fractions(v, segments, n_classes) for v in votes]
    if method == EVERY_KEYFRAME:  # the nearest keyframes count everywhere, the others where they reach
        weights = [1.0] * len(votes) if weights is None else weights
        counted = [np.ones(len(f), bool) if k < n_nearest else f.sum(axis=1) > 0 for k, f in enumerate(per_keyframe)]
        scores = weighted_average_scores(per_keyframe, weights, counted)
    else:
        scores = average_scores(per_keyframe)
    if method in FILLED_DEPTH:
        fractions = pixel_vote_fractions(votes, height * width, n_classes, weights)
        labels, confidence = decode_refined(
            scores, fractions, segments, store.color(frame_id), settings.crf, settings.projection_refined
        )
        return labels, confidence, evidence, {}
    if method == "projection_paper":
        labels, confidence = decode_paper(scores, segments, settings.crf.potts)
    else:
        labels, confidence = decode_labels(scores, segments, settings.crf)
    energy = round(labelling_energy(scores, segments, labels, settings.crf.potts), 6)
    return labels, confidence, evidence, {"energy": energy}

"""Optical-flow propagation of a whole sequence (paper 1's baseline), written as propagated labels.

Its evidence mask follows the flow chain: a pixel is reached when its flow lands inside the
previous frame on a reached pixel (on the keyframe: an annotated one), so content that enters the
view, or that the chain lost, has no evidence (labelprop.propagation.evidence_mask).
"""

from __future__ import annotations

import logging
import time

import numpy as np
from tqdm import tqdm

from labelprop.io import FrameStore
from labelprop.io.propagated import PropagationWriter
from labelprop.propagation.config_groups import PropagationSettings
from labelprop.propagation.decode import decode_labels
from labelprop.propagation.evidence_mask import evidence_mask
from labelprop.propagation.flow import check_flow_params, dense_flow, flow_targets, to_gray
from labelprop.propagation.histograms import superpixel_histograms
from labelprop.propagation.optical_flow import COMBINE, flow_order, transfer_scores
from labelprop.propagation.propagate import keyframe_label

log = logging.getLogger("labelprop")


def propagate_optical_flow(
    store: FrameStore,
    propagate: list[str],
    superpixels,
    settings: PropagationSettings,
    palette,
    out_dir,
    info: dict | None = None,
    progress: bool = True,
) -> dict:
    """Propagate the `propagate` keyframes' labels frame by frame along the flow into every other frame.

    superpixels: frame id -> (H, W) ids (SuperpixelMaps); settings: the crf group (the same CRF
    as projection) and the optical_flow group (the flow and unary). Returns the manifest's
    per-frame details.
    """
    flow_params = settings.optical_flow
    check_flow_params(flow_params)
    if flow_params.combine not in COMBINE:
        raise ValueError(f"optical_flow.combine must be one of {COMBINE}, found {flow_params.combine!r}")
    order = flow_order(store.frame_ids, propagate, where=store.root / "sequence.json")
    n_classes = len(palette)
    bins = flow_params.hsv_bins
    # frame id -> (grey, segments, histograms, labels, reached pixels); the last two steps only
    cache: dict[str, tuple] = {}

    def frame_state(frame_id: str, labels: np.ndarray | None, reached: np.ndarray | None = None) -> tuple:
        color, segments = store.color(frame_id), superpixels[frame_id]
        return to_gray(color), segments, superpixel_histograms(color, segments, bins), labels, reached

    info = {
        **(info or {}),
        "sequence": store.name,
        "propagation_keyframes": list(propagate),
        "params": settings.groups(),
    }
    with PropagationWriter(out_dir, info, palette) as writer:
        for frame_id, previous, keyframe in tqdm(order, desc=f"optical flow {store.name}", disable=not progress):
            start = time.perf_counter()
            if previous not in cache:  # a keyframe starts a chain
                cache.clear()
                annotation = keyframe_label(store, previous, n_classes)
                cache[previous] = frame_state(previous, annotation, annotation > 0)
            gray_prev, seg_prev, hist_prev, labels_prev, reached_prev = cache[previous]
            gray, segments, hist, *_ = frame_state(frame_id, None)
            flow = dense_flow(gray, gray_prev, flow_params)
            scores = transfer_scores(
                flow, segments, seg_prev, labels_prev, hist, hist_prev, n_classes, flow_params.combine
            )
            labels, confidence = decode_labels(scores, segments, settings.crf)
            targets = flow_targets(flow)
            reached = np.where(targets >= 0, reached_prev.ravel()[np.maximum(targets, 0)], False).reshape(labels.shape)
            cache = {previous: cache[previous], frame_id: (gray, segments, hist, labels, reached)}
            writer.add(
                frame_id,
                labels,
                confidence,
                {"keyframes": [keyframe], "previous": previous},
                started=start,
                evidence=evidence_mask(reached, segments, settings.evidence),
            )
    log.info(
        "%s: %d frames propagated by optical flow, %.3f s per frame",
        store.name,
        len(writer.frames),
        writer.mean_seconds(),
    )
    return writer.frames

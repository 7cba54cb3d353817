"""Superpixel scores -> per-pixel labels and confidence by the grid Potts CRF (paper 1, eq. 1)."""

from __future__ import annotations

import cv2
import numpy as np

from labelprop.crf import alpha_expansion

NO_EVIDENCE = ("crf", "unknown")


def candidate_labels(scores: np.ndarray) -> np.ndarray:
    """Class ids (>= 1) with any evidence in the frame: the only labels the CRF considers."""
    return np.flatnonzero(scores[:, 1:].max(axis=0) > 0) + 1


def decode_labels(scores: np.ndarray, segments: np.ndarray, params: dict) -> tuple[np.ndarray, np.ndarray]:
    """(labels uint8 (H, W), confidence float32 (H, W)) from superpixel scores F (n_sp, n_classes).

    Unary = -F of the pixel's superpixel; Potts weight params['potts']. A pixel may take label c
    only within params['band_px'] of a superpixel with evidence for c (superpixels without any
    evidence may take every candidate). Confidence is F of the chosen label (0 without evidence).
    """
    if params["no_evidence"] not in NO_EVIDENCE:
        raise ValueError(f"propagation.no_evidence must be one of {NO_EVIDENCE}, found {params['no_evidence']!r}")
    labels_out = np.zeros(segments.shape, dtype=np.uint8)
    candidates = candidate_labels(scores)
    if len(candidates) == 0:
        return labels_out, np.zeros(segments.shape, dtype=np.float32)
    sub = scores[:, candidates].astype(np.float32)
    no_evidence_sp = sub.max(axis=1) <= 0
    unary = -sub[segments]
    band = int(params.get("band_px", 0))
    kernel = np.ones((2 * band + 1, 2 * band + 1), np.uint8) if band > 0 else None
    allowed = np.empty(unary.shape, dtype=bool)
    for j in range(len(candidates)):
        mask = ((sub[:, j] > 0) | no_evidence_sp)[segments]
        allowed[..., j] = cv2.dilate(mask.view(np.uint8), kernel).astype(bool) if kernel is not None else mask
    start = np.argmax(sub, axis=1)[segments]
    if len(candidates) > 1:
        chosen = alpha_expansion(unary, float(params["potts"]), labels=start, allowed=allowed, max_cycles=params["max_cycles"])
    else:
        chosen = np.zeros(segments.shape, dtype=np.int32)
    labels_out = candidates[chosen].astype(np.uint8)
    confidence = np.take_along_axis(sub[segments], chosen[..., None], axis=-1)[..., 0]
    if params["no_evidence"] == "unknown":
        labels_out[no_evidence_sp[segments]] = 0
    return labels_out, confidence.astype(np.float32)

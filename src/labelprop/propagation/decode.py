"""Scores -> per-pixel labels and confidence by the grid Potts CRF (paper 1, eq. 1).

decode_labels is the default (labels restricted to those with evidence nearby, bounded cycles);
decode_paper the paper's decode as written; decode_refined adds the pixels' own votes and a
contrast-sensitive Potts term, so labels may cross superpixel boundaries.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np
from maxflow import fastmin

from labelprop.config.propagation import CrfConfig, RefinedConfig
from labelprop.crf.contrast import contrast_factors
from labelprop.crf.potts import alpha_expansion, cut_pairs

NO_EVIDENCE = ("crf", "unknown")


def candidate_labels(scores: np.ndarray) -> np.ndarray:
    """Class ids (>= 1) with any evidence in the frame: the only labels the CRF considers."""
    return np.flatnonzero(scores[:, 1:].max(axis=0) > 0) + 1


def allowed_near_evidence(evidence: list[np.ndarray], band: int) -> np.ndarray:
    """(H, W, L) bool: a pixel may take label j within `band` pixels of evidence[j] (an (H, W) mask)."""
    kernel = np.ones((2 * band + 1, 2 * band + 1), np.uint8) if band > 0 else None
    allowed = np.empty((*evidence[0].shape, len(evidence)), dtype=bool)
    for j, mask in enumerate(evidence):
        allowed[..., j] = cv2.dilate(mask.view(np.uint8), kernel).astype(bool) if kernel is not None else mask
    return allowed


@dataclass
class GridProblem:
    """The default decode's CRF: candidate classes, their superpixel scores, and per pixel the
    unary -F, the labels allowed near evidence and the warm start (the superpixel's argmax)."""

    candidates: np.ndarray  # (L,) class ids
    scores: np.ndarray  # (n_sp, L) float32 F of the candidates
    unary: np.ndarray  # (H, W, L)
    allowed: np.ndarray  # (H, W, L) bool
    start: np.ndarray  # (H, W) indices into candidates


def grid_problem(scores: np.ndarray, segments: np.ndarray, band_px: int) -> GridProblem | None:
    """The CRF decode_labels solves (None when no class has evidence). A pixel may take label c
    only within band_px of a superpixel with evidence for c; superpixels without any evidence
    may take every candidate."""
    candidates = candidate_labels(scores)
    if len(candidates) == 0:
        return None
    sub = scores[:, candidates].astype(np.float32)
    no_evidence_sp = sub.max(axis=1) <= 0
    allowed = allowed_near_evidence(
        [((sub[:, j] > 0) | no_evidence_sp)[segments] for j in range(len(candidates))], band_px
    )
    return GridProblem(candidates, sub, -sub[segments], allowed, np.argmax(sub, axis=1)[segments])


def decode_labels(scores: np.ndarray, segments: np.ndarray, crf: CrfConfig) -> tuple[np.ndarray, np.ndarray]:
    """(labels uint8 (H, W), confidence float32 (H, W)) from superpixel scores F (n_sp, n_classes).

    Unary = -F of the pixel's superpixel; Potts weight crf.potts; labels restricted to
    crf.band_px of their evidence (grid_problem). Confidence is F of the chosen label
    (0 without evidence).
    """
    if crf.no_evidence not in NO_EVIDENCE:
        raise ValueError(f"crf.no_evidence must be one of {NO_EVIDENCE}, found {crf.no_evidence!r}")
    problem = grid_problem(scores, segments, int(crf.band_px))
    if problem is None:
        return np.zeros(segments.shape, dtype=np.uint8), np.zeros(segments.shape, dtype=np.float32)
    if len(problem.candidates) > 1:
        chosen = alpha_expansion(
            problem.unary,
            float(crf.potts),
            labels=problem.start,
            allowed=problem.allowed,
            max_cycles=crf.max_cycles,
        )
    else:
        chosen = np.zeros(segments.shape, dtype=np.int32)
    labels_out = problem.candidates[chosen].astype(np.uint8)
    confidence = problem.scores[segments, chosen]
    if crf.no_evidence == "unknown":
        labels_out[(problem.scores.max(axis=1) <= 0)[segments]] = 0
    return labels_out, confidence.astype(np.float32)


def labelling_energy(scores: np.ndarray, segments: np.ndarray, labels: np.ndarray, potts: float) -> float:
    """Paper 1's eq. 1 energy per pixel of a labelling: unary -F(c) of the pixel's superpixel
    over the classes 1.. (the unknown class 0 never competes) plus potts per cut 4-neighbour pair."""
    chosen = np.clip(labels.astype(np.int64) - 1, 0, None)
    data = -scores[:, 1:].astype(np.float32)[segments, chosen].sum()
    return float(data + float(potts) * cut_pairs(chosen)) / labels.size


def decode_paper(scores: np.ndarray, segments: np.ndarray, potts: float) -> tuple[np.ndarray, np.ndarray]:
    """Paper 1's decode as written: alpha-expansion over every class, run to convergence, with
    no restriction of labels to those with evidence (PyMaxflow's grid alpha-expansion)."""
    unary = -scores[:, 1:].astype(np.float64)[segments]
    n_labels = unary.shape[-1]
    pairwise = float(potts) * (1.0 - np.eye(n_labels))
    start = np.argmin(unary, axis=-1).astype(np.int32)
    chosen = fastmin.aexpansion_grid(unary, pairwise, max_cycles=None, labels=start).astype(np.int64)
    confidence = np.take_along_axis(scores[:, 1:][segments], chosen[..., None], axis=-1)[..., 0]
    return (chosen + 1).astype(np.uint8), confidence.astype(np.float32)


def decode_refined(
    scores: np.ndarray,
    votes: np.ndarray,
    segments: np.ndarray,
    color: np.ndarray,
    crf: CrfConfig,
    refined: RefinedConfig,
) -> tuple[np.ndarray, np.ndarray]:
    """Labels that may cross superpixel boundaries where the pixels' own votes say so.

    Unary = -(F of the pixel's superpixel + vote_weight * V of the pixel itself); the Potts term
    is contrast-sensitive, so the CRF cuts a superpixel along an image edge rather than straight
    across it. A pixel may take a label within band_px of evidence for it (superpixel or vote).
    votes: (H*W, n_classes) pixel vote fractions V (labelprop.propagation.pixel_votes).
    """
    weight = float(refined.vote_weight)
    vote_classes = np.flatnonzero(votes[:, 1:].max(axis=0) > 0) + 1
    candidates = np.union1d(candidate_labels(scores), vote_classes)
    if len(candidates) == 0:
        return np.zeros(segments.shape, np.uint8), np.zeros(segments.shape, np.float32)
    sub = scores[:, candidates].astype(np.float32)
    pixel = votes[:, candidates].reshape(*segments.shape, len(candidates))
    evidence = (sub[segments] + weight * pixel) / (1.0 + weight)
    no_evidence_sp = sub.max(axis=1) <= 0
    allowed = allowed_near_evidence(
        [((sub[:, j] > 0) | no_evidence_sp)[segments] | (pixel[..., j] > 0) for j in range(len(candidates))],
        int(crf.band_px),
    )
    start = np.argmax(evidence, axis=-1)
    if len(candidates) > 1:
        factors = contrast_factors(color) if refined.contrast else None
        chosen = alpha_expansion(
            -evidence,
            float(crf.potts),
            labels=start,
            allowed=allowed,
            max_cycles=refined.max_cycles,
            edge_weights=factors,
        )
    else:
        chosen = np.zeros(segments.shape, dtype=np.int32)
    confidence = np.take_along_axis(evidence, chosen[..., None], axis=-1)[..., 0]
    return candidates[chosen].astype(np.uint8), confidence.astype(np.float32)

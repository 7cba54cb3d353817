"""Keyframe annotations as people make them, from exact ground truth.

A LabelMe annotator draws a simplified polygon around each object, leaves a sliver of
unlabelled pixels along boundaries, skips specks and now and then a small object. The
annotation is traced from the ground truth into LabelMe shapes (the same tracer that exports
propagated labels to LabelMe), rasterised back the way LabelMe's readers fill polygons, and
then thinned. These annotations are what the keyframes carry: a propagation method starts from
them, and Table II's keyframes protocol scores the evaluation keyframes against them, as paper 1
does; the dense protocol scores against the exact ground truth.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np
from scipy import ndimage

from labelprop.config.dataset import AnnotationConfig
from labelprop.config.structured import structured
from labelprop.labelme.polygons import Polygon, rasterise
from labelprop.labelme.trace import trace_shapes

STYLES = ("exact", "polygons")


def class_borders(labels: np.ndarray) -> np.ndarray:
    """(H, W) bool: pixels with a 4-neighbour of another class."""
    border = np.zeros(labels.shape, dtype=bool)
    horizontal = labels[:, 1:] != labels[:, :-1]
    vertical = labels[1:, :] != labels[:-1, :]
    border[:, 1:] |= horizontal
    border[:, :-1] |= horizontal
    border[1:, :] |= vertical
    border[:-1, :] |= vertical
    return border


def polygon_annotation(gt: np.ndarray, class_names, tolerance_px: float, min_area_px: int) -> np.ndarray:
    """(H, W) uint8: the ground truth traced into simplified LabelMe polygons and filled back."""
    shapes = trace_shapes(gt, class_names, min_area_px=min_area_px, tolerance_px=tolerance_px)
    polygons = [Polygon(shape["label"], np.asarray(shape["points"], dtype=float)) for shape in shapes]
    mapping = {name: index for index, name in enumerate(class_names)}
    height, width = gt.shape
    return rasterise(polygons, mapping, width, height, where="synthetic annotation")


def skip_small_objects(
    labels: np.ndarray, gt: np.ndarray, small_px: int, chance: float, rng: np.random.Generator
) -> np.ndarray:
    """Labels with each connected region of one class in `gt` smaller than `small_px`
    left unlabelled with probability `chance` (regions visited in a fixed order)."""
    if chance <= 0:
        return labels
    labels = labels.copy()
    for class_id in np.unique(gt):
        if class_id == 0:
            continue
        regions, n = ndimage.label(gt == class_id)
        if n == 0:
            continue
        sizes = np.bincount(regions.ravel(), minlength=n + 1)
        draws = rng.random(n + 1)
        skipped = (sizes < small_px) & (draws < chance)
        skipped[0] = False
        labels[skipped[regions]] = 0
    return labels


def annotate(
    gt: np.ndarray, annotation: AnnotationConfig | Mapping, class_names, rng: np.random.Generator
) -> np.ndarray:
    """A keyframe annotation of the (H, W) ground-truth map `gt` under the `dataset.annotation`
    settings (0 = unlabelled); keys a plain dict leaves out take the schema's defaults."""
    annotation = structured(AnnotationConfig, annotation, "dataset.annotation")
    style = annotation.style
    if style not in STYLES:
        raise ValueError(f"dataset.annotation.style {style!r} is unknown; choose one of {', '.join(STYLES)}")
    if style == "polygons":
        labels = polygon_annotation(gt, class_names, annotation.tolerance_px, annotation.min_area_px)
    else:
        labels = gt.copy()
    labels = skip_small_objects(labels, gt, annotation.small_object_px, annotation.skip_small, rng)
    boundary_px = int(annotation.boundary_px)
    if boundary_px > 0:
        band = (
            ndimage.binary_dilation(class_borders(gt), iterations=max(boundary_px - 1, 0))
            if boundary_px > 1
            else class_borders(gt)
        )
        labels[band] = 0
    return labels

"""Polygon annotations (LabelMe style: named objects, polygons in pixel coordinates) to label maps.

Shared by every reader of polygon annotations (SUN3D's annotation/index.json, LabelMe JSON):
object names are mapped to class ids through the class set, polygons are filled in the order
given (later ones paint over earlier ones, as in the annotation tools), 0 stays unlabelled.
"""

from __future__ import annotations

import difflib
import logging
from dataclasses import dataclass
from typing import Iterable

import numpy as np

from labelprop.classes import ClassSet, normalise_name
from labelprop.errors import InputError

log = logging.getLogger("labelprop")

UNKNOWN_POLICIES = ("warn", "error", "ignore")  # ignore: unknown names are left unlabelled, unreported


@dataclass(frozen=True)
class Polygon:
    name: str  # the raw object name, e.g. 'chair:3'
    points: np.ndarray  # (N, 2) float x, y in pixels (0 = centre of the first column / row)


def closest_names(name: str, classes: ClassSet, n: int = 3) -> list[str]:
    """The class and raw names of `classes` nearest to an unknown `name` (a misspelling's
    intended name, 'cabnet' -> 'cabinet'), nearest first."""
    return difflib.get_close_matches(normalise_name(name), list(classes.raw_to_id), n=n, cutoff=0.6)


def did_you_mean(name: str, classes: ClassSet) -> str:
    """' (did you mean cabinet?)' naming the class a raw name maps to where it is not its own
    class name, '' when no name is near."""
    close = [
        raw if classes.names[classes.raw_to_id[raw]] == raw else f"{raw} ({classes.names[classes.raw_to_id[raw]]})"
        for raw in closest_names(name, classes)
    ]
    return f" (did you mean {' or '.join(close)}?)" if close else ""


def class_ids(names: Iterable[str], classes: ClassSet, policy: str = "warn", where=None) -> dict[str, int]:
    """Class id of every raw object name; unknown names map to 0 (warned, or silently under
    policy 'ignore') or stop (policy 'error')."""
    if policy not in UNKNOWN_POLICIES:
        raise ValueError(f"unknown-name policy must be one of {UNKNOWN_POLICIES}, found {policy!r}")
    mapping, unknown = {}, set()
    for name in names:
        if name in mapping:
            continue
        try:
            mapping[name] = classes.id_of(name)
        except InputError:
            mapping[name] = 0
            unknown.add(name)
    if unknown:
        listed = sorted(unknown)
        text = (
            f"{len(listed)} object names are not in class set {classes.name!r}: "
            f"{listed[:30]}{' ...' if len(listed) > 30 else ''}"
        )
        if policy == "error":
            raise InputError(
                where,
                text + "; add them to a class's raw list in config/classes/ "
                "(or set dataset.unknown_names=warn or ignore to leave them unlabelled)",
            )
        if policy == "warn":
            log.warning("%s: %s; they are left unlabelled (0)", where, text)
    return mapping


def rasterise(
    polygons: Iterable[Polygon], mapping: dict[str, int], width: int, height: int, where=None, margin_px: float = 2.0
) -> np.ndarray:
    """(H, W) uint8 label map of the polygons; a vertex further than `margin_px` outside the
    image is an error (wrong image size or a corrupt annotation), nearer ones are clipped."""
    from skimage.draw import polygon as fill_polygon  # here: planning the workflow imports this module

    labels = np.zeros((height, width), dtype=np.uint8)
    for number, poly in enumerate(polygons):
        points = np.asarray(poly.points, dtype=float)
        if points.ndim != 2 or points.shape[1] != 2 or len(points) < 3:
            raise InputError(
                where, f"polygon {number} ({poly.name!r}) needs at least 3 (x, y) vertices, found shape {points.shape}"
            )
        if not np.all(np.isfinite(points)):
            raise InputError(where, f"polygon {number} ({poly.name!r}) has NaN or infinite coordinates")
        x, y = points[:, 0], points[:, 1]
        if (
            x.min() < -0.5 - margin_px
            or y.min() < -0.5 - margin_px
            or x.max() > width - 0.5 + margin_px
            or y.max() > height - 0.5 + margin_px
        ):
            raise InputError(
                where,
                f"polygon {number} ({poly.name!r}) reaches "
                f"({x.min():.1f}..{x.max():.1f}, {y.min():.1f}..{y.max():.1f}), "
                f"outside the {width}x{height} image: the annotation belongs to another image size or is corrupt",
            )
        rows, cols = fill_polygon(y, x, shape=(height, width))
        labels[rows, cols] = mapping[poly.name]
    return labels

"""Read a LabelMe JSON file as a label map, through the shared polygon rasteriser and name mapping."""

from __future__ import annotations

import json
from pathlib import Path, PurePosixPath, PureWindowsPath

import numpy as np

from labelprop.classes import ClassSet
from labelprop.errors import InputError
from labelprop.labelme.polygons import Polygon, class_ids, rasterise

LABELME_VERSION = "5.2.1"  # the JSON layout written (LabelMe 4.x and 5.x read it)


def _shape_points(shape: dict, number: int, path: Path) -> np.ndarray:
    kind = shape.get("shape_type") or "polygon"
    points = np.asarray(shape.get("points") or [], dtype=float)
    if kind == "polygon":
        if points.ndim != 2 or points.shape[1:] != (2,) or len(points) < 3:
            raise InputError(
                path,
                f"shape {number} ({shape.get('label')!r}): a polygon needs at least 3 points, found "
                f"{len(points) if points.ndim == 2 else points.size}; redraw it in LabelMe or delete it",
            )
        return points
    if kind == "rectangle":
        if points.shape != (2, 2):
            raise InputError(
                path,
                f"shape {number} ({shape.get('label')!r}): a rectangle needs 2 corner points, found {points.shape}",
            )
        (x0, y0), (x1, y1) = points
        return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])
    raise InputError(
        path,
        f"shape {number} ({shape.get('label')!r}) is a {kind!r}; only polygon and rectangle shapes carry area labels "
        "(redraw it as a polygon in LabelMe)",
    )


def frame_id_of(document: dict, path: Path) -> str:
    """The frame a LabelMe file annotates: the stem of its imagePath (else of the JSON file)."""
    image_path = document.get("imagePath") or path.name
    name = PureWindowsPath(image_path).name if "\\" in image_path else PurePosixPath(image_path).name
    return name.rsplit(".", 1)[0]


def read_labelme(
    path: str | Path,
    classes: ClassSet,
    size: tuple[int, int] | None = None,
    unknown_names: str = "warn",
    margin_px: float = 2.0,
) -> tuple[str, np.ndarray]:
    """(frame id, (H, W) uint8 class ids) of a LabelMe file; later shapes paint over earlier ones.

    `size` (width, height) is the frame store's image size: a file made for another size is an error."""
    path = Path(path)
    try:
        document = json.loads(path.read_text())
    except FileNotFoundError:
        raise InputError(path, "LabelMe file is missing") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise InputError(path, f"not a LabelMe JSON file ({exc})") from exc
    if not isinstance(document, dict) or not isinstance(document.get("shapes"), list):
        raise InputError(path, "not a LabelMe JSON file: it has no 'shapes' list")
    try:
        width, height = int(document["imageWidth"]), int(document["imageHeight"])
    except (KeyError, TypeError, ValueError):
        raise InputError(
            path, "imageWidth / imageHeight are missing: save the file from LabelMe with its image open"
        ) from None
    if size is not None and (width, height) != tuple(size):
        raise InputError(
            path,
            f"annotates a {width}x{height} image but the sequence's frames are {size[0]}x{size[1]}: "
            "annotate the frame store's colour image (see imagePath)",
        )
    polygons = []
    for number, shape in enumerate(document["shapes"]):
        label = shape.get("label")
        if not isinstance(label, str) or not label.strip():
            raise InputError(path, f"shape {number} has no label: give it a class name")
        polygons.append(Polygon(label, _shape_points(shape, number, path)))
    mapping = class_ids([p.name for p in polygons], classes, unknown_names, where=path)
    return frame_id_of(document, path), rasterise(polygons, mapping, width, height, where=path, margin_px=margin_px)


def labelme_document(shapes: list[dict], image_path: str, width: int, height: int) -> dict:
    """A LabelMe JSON document (imageData left out: LabelMe loads the image from imagePath)."""
    return {
        "version": LABELME_VERSION,
        "flags": {},
        "shapes": shapes,
        "imagePath": image_path,
        "imageData": None,
        "imageHeight": int(height),
        "imageWidth": int(width),
    }

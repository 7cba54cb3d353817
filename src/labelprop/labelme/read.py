"""Read a LabelMe JSON file as a label map, through the shared polygon rasteriser and name mapping."""

from __future__ import annotations

import json
from pathlib import Path, PurePosixPath, PureWindowsPath

import numpy as np

from labelprop.classes import ClassSet, normalise_name
from labelprop.errors import InputError
from labelprop.labelme.polygons import Polygon, class_ids, did_you_mean, rasterise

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


def read_document(path: Path) -> dict:
    """The JSON document of a LabelMe file, checked to hold a list of shapes."""
    try:
        document = json.loads(path.read_text())
    except FileNotFoundError:
        raise InputError(path, "LabelMe file is missing") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise InputError(path, f"not a LabelMe JSON file ({exc})") from exc
    if not isinstance(document, dict) or not isinstance(document.get("shapes"), list):
        raise InputError(path, "not a LabelMe JSON file: it has no 'shapes' list")
    return document


def shape_labels(document: dict, path: Path) -> list[str]:
    """The class name of every shape, in order; a shape without one is an error."""
    labels = []
    for number, shape in enumerate(document["shapes"]):
        label = shape.get("label") if isinstance(shape, dict) else None
        if not isinstance(label, str) or not label.strip():
            raise InputError(path, f"shape {number} has no label: give it a class name")
        labels.append(label)
    return labels


def unknown_labels(labels: list[str], classes: ClassSet) -> list[tuple[int, str]]:
    """(shape number, label) of every label that is no name of `classes` after its raw-name
    mapping: a misspelling, or a class of another set."""
    return [(number, label) for number, label in enumerate(labels) if normalise_name(label) not in classes.raw_to_id]


def unknown_shapes(path: str | Path, classes: ClassSet) -> list[tuple[int, str]]:
    """unknown_labels of a LabelMe file's shapes."""
    path = Path(path)
    return unknown_labels(shape_labels(read_document(path), path), classes)


def unknown_names_message(found: dict, classes: ClassSet, name_files: bool = True) -> str:
    """What is wrong with the shapes `found` ({file: [(shape number, label)]}) and how to fix
    it: one line per shape with its file (unless the error names it), number, label and the
    nearest names of the class set."""
    count = sum(len(shapes) for shapes in found.values())
    lines = [
        f"  {f'{path}: ' if name_files else ''}shape {number} {label!r}{did_you_mean(label, classes)}"
        for path, shapes in found.items()
        for number, label in shapes
    ]
    return "\n".join(
        [
            f"{count} shape label(s) name no class of class set {classes.name!r}:",
            *lines,
            "correct the label in LabelMe, add the name to a class's raw list in your own class set "
            "(labelprop ingest ... --classes my_classes.yaml), or leave such shapes unlabelled on "
            "purpose with dataset.unknown_names=ignore (an override of `labelprop run`, or "
            "`labelprop ingest ... --unknown-names ignore`)",
        ]
    )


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
    return document_labels(read_document(path), path, classes, size, unknown_names, margin_px)


def document_labels(
    document: dict,
    path: Path,
    classes: ClassSet,
    size: tuple[int, int] | None = None,
    unknown_names: str = "warn",
    margin_px: float = 2.0,
) -> tuple[str, np.ndarray]:
    """read_labelme of a document read_document has read from `path` already."""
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
    labels = shape_labels(document, path)
    unknown = unknown_labels(labels, classes) if unknown_names == "error" else []
    if unknown:
        raise InputError(path, unknown_names_message({path: unknown}, classes, name_files=False))
    polygons = [
        Polygon(label, _shape_points(shape, n, path))
        for n, (shape, label) in enumerate(zip(document["shapes"], labels))
    ]
    mapping = class_ids(labels, classes, unknown_names, where=path)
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

"""Frame store <-> LabelMe files: export propagated labels for review, import corrections as keyframes.

LabelMe opens a file from its imageData when there is one, else from imagePath resolved against
the file's own folder; opening a folder, it lists the images in it and finds each one's JSON by
name. An exported file therefore carries its image, so it opens wherever it is copied, and an
imagePath that is right in the annotation folder it is meant for, so it still opens there once
LabelMe saves it without the image."""

from __future__ import annotations

import base64
import json
from functools import partial
from pathlib import Path
from typing import Callable, Iterable

import numpy as np
from tqdm import tqdm

from labelprop.classes import ClassSet
from labelprop.errors import InputError
from labelprop.io import FrameStore, atomic_write_text
from labelprop.io.atomic import atomic_directory
from labelprop.io.images import write_label
from labelprop.io.propagated import PropagatedLabels
from labelprop.labelme.annotation_folder import annotated_files, image_path
from labelprop.labelme.read import document_labels, labelme_document, read_document, read_labelme
from labelprop.labelme.trace import trace_shapes


def _shapes_that_paint(path: Path, labels: np.ndarray, classes: ClassSet, size) -> list[dict] | None:
    """The shapes of a LabelMe file when they paint exactly `labels` (else None): a keyframe's own
    polygons, exported as drawn instead of traced again from their raster."""
    try:
        document = read_document(path)
        _, painted = document_labels(document, path, classes, size)
    except InputError:
        return None
    return document["shapes"] if np.array_equal(painted, labels) else None


def exported_labels(
    store: FrameStore, propagated: PropagatedLabels | None, keyframes: bool = True, unseen: str = "unlabelled"
) -> dict[str, Callable[[str], np.ndarray]]:
    """frame id -> the reader of the labels an export gives it: an annotated keyframe's annotation
    (unless `keyframes` is false), else the propagation's labels (`propagated`, when there is one)
    as a user gets them under `user_labels.unseen` (PropagatedLabels.user_labels)."""
    sources: dict[str, Callable[[str], np.ndarray]] = {}
    if propagated is not None:
        user_labels = partial(_user_labels, propagated, unseen)
        sources.update({f: user_labels for f in propagated.frames})
    if keyframes:  # an annotation is the truth of its frame, also where a run held it out to score
        sources.update({f: store.label for f in store.keyframes})
    return sources


def _user_labels(propagated: PropagatedLabels, unseen: str, frame_id: str) -> np.ndarray:
    return propagated.user_labels(frame_id, unseen)


def export_propagated(
    store: FrameStore,
    propagated: PropagatedLabels | None,
    classes: ClassSet,
    out_dir: str | Path,
    keyframes: bool = True,
    min_area_px: int = 10,
    tolerance_px: float = 0.5,
    progress: bool = True,
    annotation_folder: str | Path | None = None,
    unseen: str = "unlabelled",
) -> list[str]:
    """Write <out_dir>/<frame id>.json for every annotated keyframe (unless `keyframes` is false)
    and every other frame of the propagation; the folder is replaced whole. Returns the ids.

    `annotation_folder` is where the files are meant to go (results/annotations/NAME/; default
    out_dir): imagePath is relative to it, and a keyframe whose file there paints its label map
    keeps that file's shapes, so export, import and export again give the same files."""
    out_dir = Path(out_dir)
    folder = Path(annotation_folder) if annotation_folder is not None else out_dir
    sources = exported_labels(store, propagated, keyframes, unseen)
    drawn = annotated_files(folder) if keyframes and annotation_folder is not None else {}
    annotated = set(store.keyframes)
    order = [f for f in store.frame_ids if f in sources]
    width, height = store.size
    with atomic_directory(out_dir) as tmp:
        for frame_id in tqdm(order, desc=f"labelme export {store.name}", disable=not progress):
            labels = sources[frame_id](frame_id)
            shapes = None
            if frame_id in drawn and frame_id in annotated:
                shapes = _shapes_that_paint(drawn[frame_id], labels, classes, store.size)
            if shapes is None:
                shapes = trace_shapes(labels, classes.names, min_area_px, tolerance_px)
            document = labelme_document(shapes, image_path(store, frame_id, folder), width, height)
            document["imageData"] = base64.b64encode(store.color_path(frame_id).read_bytes()).decode("ascii")
            (tmp / f"{frame_id}.json").write_text(json.dumps(document, indent=1) + "\n")
    return order


def import_keyframes(
    store_root: str | Path,
    json_paths: Iterable[str | Path],
    classes: ClassSet,
    unknown_names: str = "warn",
    margin_px: float = 2.0,
) -> list[str]:
    """Make the frames of these LabelMe files annotated keyframes of the store (labels/<id>.png,
    sequence.json's keyframes); a frame that is a keyframe already gets the new labels. Every file
    is read and checked before anything is written. Returns the imported frame ids."""
    store = FrameStore(store_root)
    if store.meta.class_set != classes.name:
        raise InputError(
            store.root / "sequence.json",
            f"the store uses class set {store.meta.class_set!r}, not {classes.name!r}: pass the matching class set",
        )
    imported: dict[str, object] = {}
    for path in json_paths:
        frame_id, labels = read_labelme(path, classes, store.size, unknown_names, margin_px)
        if frame_id not in store.frame_ids:
            raise InputError(
                path,
                f"imagePath names frame {frame_id!r}, which is not a frame of {store.name}: "
                "annotate the images of the store's color/ folder",
            )
        if frame_id in imported:
            raise InputError(path, f"frame {frame_id!r} appears in two LabelMe files: keep one")
        imported[frame_id] = labels
    if not imported:
        raise InputError(store.root, "no LabelMe files given to import")
    for frame_id, labels in imported.items():
        write_label(store.label_path(frame_id), labels, classes.palette)
    meta = store.meta
    wanted = set(meta.keyframes) | set(imported)
    meta.keyframes = [f for f in meta.frame_ids if f in wanted]
    atomic_write_text(store.root / "sequence.json", meta.to_json())
    return [f for f in meta.frame_ids if f in imported]


def drop_keyframes(store_root: str | Path, frame_ids: Iterable[str]) -> list[str]:
    """Make these frames plain frames again (their LabelMe files were deleted): label maps removed,
    sequence.json's keyframes without them. Returns the frame ids dropped."""
    store = FrameStore(store_root)
    wanted = set(frame_ids)
    dropped = [f for f in store.keyframes if f in wanted]
    if not dropped:
        return []
    meta = store.meta
    meta.keyframes = [f for f in meta.keyframes if f not in dropped]
    meta.evaluation_only = [f for f in meta.evaluation_only if f not in dropped]
    atomic_write_text(store.root / "sequence.json", meta.to_json())
    for frame_id in dropped:
        store.label_path(frame_id).unlink(missing_ok=True)
    return dropped

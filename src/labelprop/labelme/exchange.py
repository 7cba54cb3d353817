"""Frame store <-> LabelMe files: export propagated labels for review, import corrections as keyframes."""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Iterable

from tqdm import tqdm

from labelprop.classes import ClassSet
from labelprop.errors import InputError
from labelprop.io import FrameStore, atomic_write_text
from labelprop.io.atomic import atomic_directory
from labelprop.io.images import write_label
from labelprop.io.propagated import PropagatedLabels
from labelprop.labelme.read import labelme_document, read_labelme
from labelprop.labelme.trace import trace_shapes


def export_propagated(
    store: FrameStore,
    propagated: PropagatedLabels | None,
    classes: ClassSet,
    out_dir: str | Path,
    keyframes: bool = True,
    min_area_px: int = 10,
    tolerance_px: float = 0.5,
    progress: bool = True,
) -> list[str]:
    """Write <out_dir>/<frame id>.json for every propagated frame (and the annotated keyframes,
    unless `keyframes` is false); imagePath points at the store's colour image, relative to the
    JSON, so LabelMe opens the frame with its labels. The folder is replaced whole. Returns the ids."""
    out_dir = Path(out_dir)
    sources = {}
    if keyframes:
        sources.update({f: store.label for f in store.keyframes})
    if propagated is not None:
        sources.update({f: propagated.labels for f in propagated.frames})
    order = [f for f in store.frame_ids if f in sources]
    width, height = store.size
    with atomic_directory(out_dir) as tmp:
        for frame_id in tqdm(order, desc=f"labelme export {store.name}", disable=not progress):
            shapes = trace_shapes(sources[frame_id](frame_id), classes.names, min_area_px, tolerance_px)
            image_path = os.path.relpath(store.color_path(frame_id).resolve(), out_dir.resolve()).replace(os.sep, "/")
            document = labelme_document(shapes, image_path, width, height)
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
        write_label(store.root / "labels" / f"{frame_id}.png", labels, classes.palette)
    meta = store.meta
    wanted = set(meta.keyframes) | set(imported)
    meta.keyframes = [f for f in meta.frame_ids if f in wanted]
    atomic_write_text(store.root / "sequence.json", meta.to_json())
    return [f for f in meta.frame_ids if f in imported]

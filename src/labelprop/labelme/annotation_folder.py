"""The annotation folder: one LabelMe file per frame to annotate, next to nothing else.

Suggested frames get an empty LabelMe document whose imagePath points at the store's colour
image, so `labelme <folder>` opens them ready to draw. A file with at least one shape is an
annotation; files already there are never overwritten (annotations are kept).

The keyframe record (KEYFRAME_RECORD, beside the sequence's workflow outputs) is what the jobs that
read labels take as input instead of the whole frame store: it changes exactly when the keyframes
or their label maps do, so a new, changed or deleted annotation reruns those jobs and never the
ones that read frames only (superpixels, poses)."""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

from labelprop.io import FrameStore, atomic_write_text
from labelprop.labelme.read import frame_id_of, labelme_document


def image_path(store: FrameStore, frame_id: str, folder: Path) -> str:
    return os.path.relpath(store.color_path(frame_id).resolve(), folder.resolve()).replace(os.sep, "/")


def annotated_files(folder: Path) -> dict[str, Path]:
    """frame id -> LabelMe file of the folder that has at least one shape (unreadable files count
    as annotated, so that importing them reports what is wrong instead of skipping them)."""
    found = {}
    for path in sorted(Path(folder).glob("*.json")) if Path(folder).is_dir() else []:
        try:
            document = json.loads(path.read_text())
            if not document.get("shapes"):
                continue
            found[frame_id_of(document, path)] = path
        except (OSError, ValueError, AttributeError):
            found[path.stem] = path
    return found


def write_stubs(store: FrameStore, folder: Path, frame_ids) -> list[Path]:
    """Empty LabelMe files for `frame_ids` that have no file yet; returns every file of those frames."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    width, height = store.size
    paths = []
    for frame_id in frame_ids:
        path = folder / f"{frame_id}.json"
        if not path.exists():
            document = labelme_document([], image_path(store, frame_id, folder), width, height)
            atomic_write_text(path, json.dumps(document, indent=1) + "\n")
        paths.append(path)
    return paths


def changed_annotations(store: FrameStore, drawn: dict[str, Path]) -> list[Path]:
    """Annotated files (`drawn`, annotated_files of the folder) whose frame is not a keyframe yet
    or was saved after its label map."""
    changed = []
    for frame_id, path in drawn.items():
        label = store.label_path(frame_id)
        if frame_id not in store.keyframes or not label.is_file() or path.stat().st_mtime > label.stat().st_mtime:
            changed.append(path)
    return changed


KEYFRAME_RECORD = "annotations.json"


def removed_keyframes(store: FrameStore, drawn: dict[str, Path]) -> list[str]:
    """Keyframes whose LabelMe file is gone (or has no shape left) from `drawn` (annotated_files
    of the folder): the folder is the one record of a project's annotations, so they stop being
    keyframes."""
    return [f for f in store.keyframes if f not in drawn]


def keyframe_record(store: FrameStore) -> str:
    """The keyframe ids and a digest of each label map, as JSON text."""
    digests = {f: hashlib.sha256(store.label_path(f).read_bytes()).hexdigest() for f in store.keyframes}
    return json.dumps({"sequence": store.name, "keyframes": digests}, indent=1) + "\n"


def write_keyframe_record(store: FrameStore, path: Path) -> bool:
    """Write the record where its content differs (only then do its readers rerun); True if written."""
    path = Path(path)
    text = keyframe_record(store)
    if path.is_file() and path.read_text() == text:
        return False
    atomic_write_text(path, text)
    return True

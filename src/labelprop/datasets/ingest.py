"""One entry point that ingests a sequence of any configured dataset into the frame store."""

from __future__ import annotations

import dataclasses
import importlib
from functools import partial
from pathlib import Path

from labelprop.classes import ClassSet
from labelprop.errors import InputError

# dataset.name -> reader module (each has plan(source, name, classes, options) -> Plan)
READERS = {
    "sun3d": "labelprop.datasets.sun3d",
    "nyu": "labelprop.datasets.nyu",
    "tum": "labelprop.datasets.tum",
    "sevenscenes": "labelprop.datasets.sevenscenes",
    "folder": "labelprop.datasets.folder",
    "rosbag": "labelprop.datasets.rosbag",
    "scannet": "labelprop.datasets.scannet",
}

# <source>/annotations/<frame>.json: LabelMe files (`labelprop suggest`, then LabelMe) that make
# their frames keyframes at every ingest, so re-ingesting a sequence never loses them.
ANNOTATIONS = "annotations"


def reader(name: str):
    if name not in READERS:
        raise ValueError(f"dataset.name={name!r} is not a known dataset (synthetic, {', '.join(READERS)})")
    return importlib.import_module(READERS[name])


def convert(
    dataset_name: str,
    source: str | Path,
    out_dir: str | Path,
    name: str,
    classes: ClassSet,
    options,
    progress: bool = True,
) -> None:
    """Read one real sequence folder (or NYU .mat) and write it as a frame store."""
    from labelprop.datasets.real import write_plan

    plan = reader(dataset_name).plan(Path(source), name, classes, options)
    plan = with_annotations(plan, Path(source) / ANNOTATIONS, classes, options)
    write_plan(plan, out_dir, classes.palette, progress=progress, desc=f"ingest {dataset_name} {name}")


def _labelled(load, labels):
    return dataclasses.replace(load(), label=labels)


def with_annotations(plan, folder: Path, classes: ClassSet, options):
    """The plan with the frame of each annotated LabelMe file in `folder` as a keyframe holding
    that file's labels (over any label the dataset has for it). Every file is read and checked
    before a frame is written; files without shapes (suggested, not yet drawn) are skipped."""
    from labelprop.labelme.annotation_folder import annotated_files
    from labelprop.labelme.read import read_labelme

    files = annotated_files(folder)
    if not files:
        return plan
    frames = {f.frame_id: f for f in plan.frames}
    size = plan.meta.size
    for path in files.values():
        frame_id, labels = read_labelme(path, classes, size, options.unknown_names, options.polygon_margin_px)
        if frame_id not in frames:
            raise InputError(
                path,
                f"annotates frame {frame_id!r}, which is not among the {len(frames)} ingested frames of "
                f"{plan.meta.name}: ingest with the frame range it was annotated in (--start, --stride, --limit; "
                "dataset.frame_start, frame_stride), or remove the file",
            )
        frame = frames[frame_id]
        frame.keyframe = True
        frame.load = partial(_labelled, frame.load, labels)
    return plan


def source_of(dataset: dict, spec: dict) -> Path:
    """Where sequence `spec` of a real dataset lives: <dataset.root>/<name> (or, for a name
    'place__scan', SUN3D's mirror layout <dataset.root>/place/scan)."""
    if not dataset.get("root"):
        raise InputError(
            None,
            f"dataset.root is not set: point it at the {dataset['name']} folder, "
            f"e.g. dataset.root=/data/{dataset['name']}",
        )
    root = Path(dataset["root"])
    source = root / spec["name"]
    if not source.exists() and "__" in spec["name"]:
        nested = root / spec["name"].replace("__", "/")
        if nested.exists():
            return nested
    if not source.exists():
        raise InputError(source, missing_sequence_message(root, spec["name"]))
    return source


def missing_sequence_message(root: Path, name: str) -> str:
    """Why the folder of sequence `name` is not found, with what dataset.root does hold, so a
    typo in the experiment's sequence name or a wrong root shows at once."""
    if not root.is_dir():
        return (
            f"the experiment's sequence {name!r} is not there: dataset.root={root} is not a folder; "
            "point dataset.root at the dataset"
        )
    present = sorted(p.name for p in root.iterdir() if not p.name.startswith("."))
    listed = ", ".join(present[:10]) + (" ..." if len(present) > 10 else "") if present else "nothing"
    return (
        f"the experiment's sequence {name!r} has no folder in dataset.root={root} (it holds {listed}); "
        "fix the sequence name in the experiment (experiment.*_sequences) or dataset.root"
    )


def ingest_sequence(dataset: dict, spec: dict, class_set: dict, out_dir: str | Path, progress: bool = True) -> None:
    """Write the frame store of sequence `spec` of `dataset` (config dicts) to `out_dir`."""
    classes = ClassSet.from_dict(class_set)
    name = dataset["name"]
    if name == "synthetic":
        from labelprop.datasets.generate import write_synthetic_sequence

        write_synthetic_sequence(out_dir, spec, dataset, classes, progress=progress)
        return
    from labelprop.datasets.real import ReadOptions

    reader(name)  # unknown names fail before anything is read
    convert(
        name, source_of(dataset, spec), out_dir, spec["name"], classes, ReadOptions.from_config(dataset, spec), progress
    )

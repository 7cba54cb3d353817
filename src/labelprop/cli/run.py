"""`labelprop run NAME [OVERRIDE ...]`: import the saved LabelMe annotations, run the workflow's
propagation for the sequence, and build the review page."""

from __future__ import annotations

import logging
import os
from contextlib import contextmanager
from pathlib import Path

from labelprop.classes import ClassSet
from labelprop.cli.ingest import link_source
from labelprop.cli.project import Project
from labelprop.cli.workflow import planned_jobs, run_workflow
from labelprop.errors import InputError
from labelprop.io import FrameStore
from labelprop.labelme.annotation_folder import (
    annotated_files,
    changed_annotations,
    removed_keyframes,
    write_keyframe_record,
)
from labelprop.labelme.exchange import drop_keyframes, import_keyframes
from labelprop.labelme.read import (
    document_labels,
    read_document,
    shape_labels,
    unknown_names_message,
    unknown_shapes,
)
from labelprop.propagation.stretches import SEPARATOR, Stretch

log = logging.getLogger("labelprop")

HELP = """Import the LabelMe files saved in results/annotations/NAME/ as keyframes (only new or changed
ones), then run the workflow (the same rules and cache as snakemake) to propagate labels to every
frame, then build the review page. Any Hydra override is accepted, e.g. crf.potts=5.0.

Every shape's label must name a class of the sequence's class set (or a raw name listed under
one): a name outside it stops the run before anything is imported, naming the file, the shape and
the nearest class names. dataset.unknown_names=ignore leaves such shapes unlabelled on purpose.
With -n nothing is imported or run: it lists the files it would import and the jobs that would run."""


def add_parser(sub) -> None:
    p = sub.add_parser("run", help="propagate the annotations to every frame", description=HELP)
    p.add_argument("name", metavar="NAME")
    p.add_argument("overrides", nargs="*", metavar="OVERRIDE", help="Hydra overrides (key=value)")
    p.add_argument("--cores", "-j", type=int, default=2, help="jobs side by side (default 2)")
    p.add_argument(
        "--dry-run", "-n", action="store_true", help="list the annotations to import and the jobs, change nothing"
    )
    p.set_defaults(run=run)


def check_class_names(files, classes: ClassSet, policy: str) -> None:
    """Every shape label of the annotation files names a class after the raw-name mapping, checked
    before anything is imported or run: a misspelt name would silently leave its shape unlabelled.
    dataset.unknown_names says what an unknown name does: error (stop), warn, or ignore."""
    if policy == "ignore":
        return
    found = {path: shapes for path in files if (shapes := unknown_shapes(path, classes))}
    if not found:
        return
    message = unknown_names_message(found, classes)
    if policy == "error":
        raise InputError(None, f"{message}\nnothing was imported or run")
    log.warning("%s\nthose shapes are left unlabelled (0)", message)


def planned_imports(store: FrameStore, files, classes: ClassSet, margin_px: float) -> list[tuple[str, Path, list]]:
    """(frame id, file, shape labels) of each file as the import would take it, every file read
    and checked as the import reads it, nothing written."""
    planned = []
    for path in files:
        document = read_document(path)
        frame_id, _ = document_labels(document, path, classes, store.size, "ignore", margin_px)
        if frame_id not in store.frame_ids:
            raise InputError(path, f"imagePath names frame {frame_id!r}, which is not a frame of {store.name}")
        planned.append((frame_id, path, shape_labels(document, path)))
    return planned


def pending_annotations(project: Project, config: dict) -> tuple[FrameStore, list[Path], list[str], ClassSet]:
    """The store, the LabelMe files to import into it (new or changed), the keyframes whose file
    was deleted and the class set, once every annotation's class names are checked."""
    classes = ClassSet.from_dict(config["classes"]["propagation"])
    drawn = annotated_files(project.annotations)
    check_class_names(drawn.values(), classes, config["dataset"]["unknown_names"])
    store = FrameStore(project.store(config))
    return store, changed_annotations(store, drawn), removed_keyframes(store, drawn), classes


def require_keyframes(project: Project, keyframes, pending) -> None:
    if not keyframes and not pending:
        raise InputError(
            project.annotations,
            f"no annotated frame yet: run `labelprop suggest {project.name} --budget 5`, "
            "draw polygons in the LabelMe files it writes, save them, and run again",
        )


@contextmanager
def store_time_kept(root: Path):
    """The store's time as Snakemake reads it (its .snakemake_timestamp, else the folder's own
    time, which renaming sequence.json into place renews) is the same after the block as before."""
    if (root / ".snakemake_timestamp").is_file():
        yield  # the import writes inside the store, never that file
        return
    before = os.stat(root)
    try:
        yield
    finally:
        os.utime(root, ns=(before.st_atime_ns, before.st_mtime_ns))


def import_annotations(project: Project, config: dict) -> FrameStore:
    """The changed LabelMe files into the store now, keyframes whose file was deleted out of it
    (the workflow's ingest reads the files too, should it write the store again), then the keyframe
    record. The store's own time stays as the workflow left it, so the jobs that read frames only
    (superpixels, poses) do not rerun; the record is newer when the keyframes changed, so the jobs
    that read labels do."""
    store, changed, removed, classes = pending_annotations(project, config)
    source = project.source_link
    if source.is_symlink() and source.resolve().is_dir():
        link_source(project, source.resolve())  # a project ingested as one link: its ingest gets the annotations too
    with store_time_kept(store.root):
        if changed:
            # the names were checked above, so the import maps them without a second report
            ids = import_keyframes(store.root, changed, classes, "ignore", config["dataset"]["polygon_margin_px"])
            print(f"{store.name}: imported {len(ids)} annotated frames: {', '.join(ids)}")
        if removed:
            drop_keyframes(store.root, removed)
            print(f"{store.name}: dropped {len(removed)} keyframes whose LabelMe file is gone: {', '.join(removed)}")
    store = FrameStore(store.root)
    require_keyframes(project, store.keyframes, [])
    write_keyframe_record(store, project.keyframe_record(config))
    return store


def dry_run(project: Project, config: dict, overrides) -> None:
    """What `run` would do, with nothing imported, run or written: the files it would import
    and the jobs that would run, planned against the keyframes as the import would leave them."""
    store, changed, removed, classes = pending_annotations(project, config)
    require_keyframes(project, [f for f in store.keyframes if f not in removed], changed)
    planned = planned_imports(store, changed, classes, config["dataset"]["polygon_margin_px"]) if changed else []
    if planned:
        print(f"{store.name}: would import {len(planned)} annotated frames (a dry run imports nothing):")
        for frame_id, path, labels in planned:
            print(f"  {frame_id}  {path}  ({len(labels)} shapes: {', '.join(sorted(set(labels)))})")
    else:
        print(f"{store.name}: no new or changed annotation to import ({len(store.keyframes)} keyframes)")
    if removed:
        print(f"{store.name}: would drop {len(removed)} keyframes whose LabelMe file is gone: {', '.join(removed)}")
    imported = {frame_id for frame_id, _, _ in planned}
    keyframes = [f for f in store.frame_ids if (f in store.keyframes and f not in removed) or f in imported]
    jobs = planned_jobs(
        project,
        [project.propagated(config), project.calibration(config)],
        overrides,
        forced_by_import(project, config, store, imported, removed),
        keyframes,
    )
    print_plan(project, store, jobs, bool(changed or removed))


def forced_by_import(project: Project, config: dict, store: FrameStore, imported, removed) -> list[str]:
    """What the import would change that Snakemake cannot see yet: the split (every keyframe
    change renews it) and the stretches bounded by a keyframe whose label map it rewrites."""
    if not imported and not removed:
        return []
    rewritten = set(imported) & set(store.keyframes)
    folder = project.stretches(config)
    stretches = sorted(p for p in folder.iterdir() if p.is_dir()) if folder.is_dir() else []
    return [
        "split",
        *(str(p) for p in stretches if SEPARATOR in p.name and rewritten & set(Stretch.parse(p.name).bounds)),
    ]


def print_plan(project: Project, store: FrameStore, jobs, imported: bool) -> None:
    if not jobs:
        print(f"{store.name}: no job to run, the propagated labels are up to date")
        return
    why = " (they read the keyframes, which the import changes)" if imported else ""
    print(f"{store.name}: the workflow would run {len(jobs)} jobs{why}:")
    width = max(len(rule) for rule, _ in jobs)
    for rule, outputs in jobs:
        print(f"  {rule:<{width}}  {', '.join(outputs)}")
    print(f"then the review page {project.viewer / 'index.html'} would be built")


def run(args) -> None:
    from labelprop.cli.review import build_review

    project = Project(args.name, args.directory)
    config = project.config(args.overrides)
    if args.dry_run:
        dry_run(project, config, args.overrides)
        return
    store = import_annotations(project, config)
    target = project.propagated(config)
    run_workflow(project, [target, project.calibration(config)], args.overrides, args.cores)
    page = build_review(project, config, store)
    print(
        f"{store.name}: {len(store.keyframes)} keyframes propagated to {len(store.frame_ids)} frames\n"
        f"  labels   {target}\n  review   {page}\nnext: labelprop review {store.name}   or   "
        f"labelprop export {store.name} --format png"
    )

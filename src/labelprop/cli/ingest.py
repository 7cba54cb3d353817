"""`labelprop ingest FORMAT SRC NAME`: a recording into the frame store, and an experiment for it."""

from __future__ import annotations

import argparse
from pathlib import Path

from labelprop.cli.experiment_file import write_experiment
from labelprop.cli.project import Project
from labelprop.datasets.ingest import ANNOTATIONS, READERS, ingest_sequence
from labelprop.errors import InputError
from labelprop.io import FrameStore

HELP = """Read a recording into the frame store every stage reads (results/data/<format>/NAME) and write
the experiment that runs it (results/config/experiment/NAME.yaml).

Formats: folder (your own recording: color/, depth/, intrinsics.json or intrinsics.txt, optional
TUM poses.txt; poses are estimated when it is missing), sevenscenes, tum, sun3d, nyu."""


def add_parser(sub) -> None:
    p = sub.add_parser(
        "ingest",
        help="read a recording into the frame store",
        description=HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("format", choices=sorted(READERS), help="how SRC is laid out")
    p.add_argument("source", type=Path, metavar="SRC", help="the recording's folder")
    p.add_argument("name", metavar="NAME", help="the sequence's name in every later command (letters, digits, _ and -)")
    p.add_argument(
        "--depth-scale", type=float, default=None, help="depth counts per metre (folder default 1000: millimetres)"
    )
    p.add_argument(
        "--intrinsics",
        type=float,
        nargs=4,
        metavar=("FX", "FY", "CX", "CY"),
        default=None,
        help="the colour camera in pixels, instead of the folder's intrinsics file",
    )
    p.add_argument("--start", type=int, default=0, help="first frame to take")
    p.add_argument("--stride", type=int, default=1, help="take every n-th frame")
    p.add_argument("--limit", type=int, default=None, help="at most this many frames")
    p.add_argument("--classes", default="paper1", help="class set in config/classes/ (default paper1)")
    p.set_defaults(run=run)


def link_source(project: Project, source: Path) -> None:
    """results/sources/NAME: a folder linking each entry of the recording, plus annotations/ ->
    results/annotations/NAME, so the workflow's ingest rule reads the same recording and makes the
    annotated frames keyframes every time it runs (the LabelMe files are the one record of them)."""
    folder = project.source_link
    target = source.resolve()
    if folder.is_symlink() or folder.is_file():
        folder.unlink()  # a single link: an older project, or a recording that is one file (NYU .mat)
    if not target.is_dir():
        folder.parent.mkdir(parents=True, exist_ok=True)
        folder.symlink_to(target)
        return
    folder.mkdir(parents=True, exist_ok=True)
    for old in folder.iterdir():
        if old.is_symlink():
            old.unlink()  # ingesting NAME again (perhaps from elsewhere) links afresh
    for entry in sorted(target.iterdir()):
        if entry.name != ANNOTATIONS:
            (folder / entry.name).symlink_to(entry, target_is_directory=entry.is_dir())
    project.annotations.mkdir(parents=True, exist_ok=True)
    (folder / ANNOTATIONS).symlink_to(project.annotations, target_is_directory=True)


def run(args) -> None:
    project = Project(args.name, args.directory)
    if not args.source.exists():
        raise InputError(args.source, "recording folder is missing: give the folder holding color/ and depth/")
    options = {"frame_start": args.start, "frame_stride": args.stride}
    if args.depth_scale is not None:
        options["depth_scale"] = args.depth_scale
    if args.intrinsics is not None:
        options["intrinsics"] = list(args.intrinsics)
    link_source(project, args.source)
    write_experiment(project, args.format, False, options, args.limit, args.classes)
    config = project.config()
    spec = config["experiment"]["propagation_sequences"][0]
    store_dir = project.store(config)
    ingest_sequence(config["dataset"], spec, config["classes"]["propagation"], store_dir)
    store = FrameStore(store_dir)
    write_experiment(project, args.format, not store.meta.has_poses, options, args.limit, args.classes)
    poses = "from the recording" if store.meta.has_poses else "to be estimated by the workflow (no poses.txt)"
    print(
        f"{store.name}: {len(store.frame_ids)} frames {store.size[0]}x{store.size[1]}, poses {poses}\n"
        f"  store       {store_dir}\n  experiment  {project.experiment_file}\n"
        f"next: labelprop suggest {store.name} --budget 5"
    )

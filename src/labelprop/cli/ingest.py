"""`labelprop ingest FORMAT SRC NAME`: a recording into the frame store, and an experiment for it."""

from __future__ import annotations

import argparse
from pathlib import Path

from labelprop.cli.experiment_file import class_set_choice, write_class_set, write_experiment
from labelprop.cli.project import Project
from labelprop.cli.rollback import rolled_back_on_failure
from labelprop.datasets.ingest import ANNOTATIONS, READERS, ingest_sequence
from labelprop.errors import InputError
from labelprop.io import FrameStore
from labelprop.labelme.polygons import UNKNOWN_POLICIES

HELP = """Read a recording into the frame store every stage reads (results/data/<format>/NAME) and write
the experiment that runs it (results/config/experiment/NAME.yaml).

Formats: folder (your own recording: color/, depth/, intrinsics.json or intrinsics.txt, optional
TUM poses.txt; poses are estimated when it is missing), rosbag (a ROS 1 .bag or ROS 2 .db3/.mcap
with colour, depth aligned to colour and camera_info; poses are estimated), scannet (a .sens file,
poses included), sevenscenes, tum, sun3d, nyu.

An ingest that fails names your own file and the option that fixes it, and leaves the working
folder as it was (no experiment, links, annotation folder or store of a first ingest)."""


def at_least(kind, low, above: bool = False):
    """An argparse type: a number of `kind` >= low (> low with `above`), so a bad option is named
    as the option, before anything is written."""

    def parse(text: str):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, found {text!r}") from None
        if value < low or (above and value == low):
            raise argparse.ArgumentTypeError(f"must be {'>' if above else '>='} {low}, found {text}")
        return value

    return parse


def add_parser(sub) -> None:
    p = sub.add_parser(
        "ingest",
        help="read a recording into the frame store",
        description=HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("format", choices=sorted(READERS), help="how SRC is laid out")
    p.add_argument("source", type=Path, metavar="SRC", help="the recording's folder or file (ROS bag, .sens)")
    p.add_argument("name", metavar="NAME", help="the sequence's name in every later command (letters, digits, _ and -)")
    p.add_argument(
        "--depth-scale",
        type=at_least(float, 0, above=True),
        default=None,
        help="depth counts per metre (folder default 1000: millimetres)",
    )
    p.add_argument(
        "--intrinsics",
        type=float,
        nargs=4,
        metavar=("FX", "FY", "CX", "CY"),
        default=None,
        help="the colour camera in pixels, instead of the folder's intrinsics file",
    )
    for topic in ("color", "depth", "camera-info"):
        p.add_argument(
            f"--{topic}-topic", default=None, help=f"rosbag: the {topic.replace('-', '_')} topic (default: picked)"
        )
    p.add_argument("--start", type=at_least(int, 0), default=0, help="first frame to take")
    p.add_argument("--stride", type=at_least(int, 1), default=1, help="take every n-th frame")
    p.add_argument("--limit", type=at_least(int, 1), default=None, help="at most this many frames")
    p.add_argument(
        "--classes",
        default="paper1",
        help="class set: a name in config/classes/ (default paper1) or a YAML file of your own, laid out "
        "as config/classes/paper1.yaml (names under unknown's raw list are left unlabelled on purpose)",
    )
    p.add_argument(
        "--unknown-names",
        choices=UNKNOWN_POLICIES,
        default=None,
        help="a LabelMe label outside the class set: error (stop, the default), warn, or ignore "
        "(leave its shape unlabelled); sun3d and nyu default to warn for their own object names",
    )
    p.set_defaults(run=run)


def link_source(project: Project, source: Path) -> None:
    """results/sources/NAME: a folder linking each entry of the recording (a recording that is one
    file, a ROS bag or .sens, under its own name, which says its format), plus annotations/ ->
    results/annotations/NAME, so the workflow's ingest rule reads the same recording and makes the
    annotated frames keyframes every time it runs (the LabelMe files are the one record of them)."""
    folder = project.source_link
    target = source.resolve()
    if folder.is_symlink() or folder.is_file():
        folder.unlink()  # a single link, as older versions left it
    folder.mkdir(parents=True, exist_ok=True)
    for old in folder.iterdir():
        if old.is_symlink():
            old.unlink()  # ingesting NAME again (perhaps from elsewhere) links afresh
    for entry in sorted(target.iterdir()) if target.is_dir() else [target]:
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
    for key in ("unknown_names", "color_topic", "depth_topic", "camera_info_topic"):
        if getattr(args, key) is not None:
            options[key] = getattr(args, key)
    classes, own_classes = class_set_choice(project, args.classes)
    with rolled_back_on_failure(project, args.source.absolute()) as rollback:
        link_source(project, args.source)
        if own_classes is not None:
            rollback.track_file(project.class_set_file(classes))
            write_class_set(project, own_classes, Path(args.classes).absolute())
        write_experiment(project, args.format, False, options, args.limit, classes)
        config = project.config()
        spec = config["experiment"]["propagation_sequences"][0]
        store_dir = project.store(config)
        rollback.track_folder(store_dir)
        ingest_sequence(config["dataset"], spec, config["classes"]["propagation"], store_dir)
        store = FrameStore(store_dir)
        write_experiment(project, args.format, not store.meta.has_poses, options, args.limit, classes)
    poses = "from the recording" if store.meta.has_poses else "to be estimated by the workflow (no poses.txt)"
    print(
        f"{store.name}: {len(store.frame_ids)} frames {store.size[0]}x{store.size[1]}, poses {poses}\n"
        f"  store       {store_dir}\n  experiment  {project.experiment_file}\n"
        f"next: labelprop suggest {store.name} --budget 5"
    )

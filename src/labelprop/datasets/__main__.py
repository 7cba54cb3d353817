"""Convert a real RGB-D sequence to a frame store by hand:

python -m labelprop.datasets <sun3d|nyu|tum|sevenscenes|folder|rosbag|scannet> <source> <frame store> [options]
"""

from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path

from labelprop.classes import load_class_set
from labelprop.datasets.ingest import READERS, convert
from labelprop.datasets.real import ReadOptions
from labelprop.errors import InputError


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m labelprop.datasets", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    p.add_argument("dataset", choices=sorted(READERS))
    p.add_argument(
        "source",
        type=Path,
        help="sequence folder (NYU: raw scene folder or nyu_depth_v2_labeled.mat; a ROS bag, a .sens)",
    )
    p.add_argument("store", type=Path, help="frame store folder to write (replaced whole on success)")
    p.add_argument("--sequence", help="sequence name (default: the source folder's name; NYU .mat: the scene to take)")
    p.add_argument(
        "--classes", default="paper1", help="class set name in config/classes/ or a YAML path (default paper1)"
    )
    p.add_argument("--start", type=int, default=0, help="first frame")
    p.add_argument("--stop", type=int, default=None, help="stop before this frame")
    p.add_argument("--stride", type=int, default=1, help="take every n-th frame")
    p.add_argument("--limit", type=int, default=None, help="at most this many frames")
    p.add_argument("--tolerance", type=float, default=None, help="colour/depth association tolerance in seconds")
    p.add_argument("--unknown-names", choices=["warn", "error"], default="warn")
    p.add_argument("--color-format", choices=["png", "jpg"], default=None)
    p.add_argument("--labeled-mat", default=None, help="NYU: labelled .mat whose frames become keyframes")
    p.add_argument("--no-register", action="store_true", help="NYU: keep depth in the depth camera")
    for topic in ("color", "depth", "camera-info"):
        p.add_argument(f"--{topic}-topic", default=None, help=f"rosbag: the {topic.replace('-', '_')} topic")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    return p


def main(argv=None) -> int:
    args = parser().parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(levelname)s %(message)s")
    defaults = {"tum": 0.02, "sun3d": 0.05, "nyu": 0.05, "sevenscenes": 0.02}
    options = ReadOptions(
        frame_start=args.start,
        frame_stop=args.stop,
        frame_stride=args.stride,
        frame_limit=args.limit,
        association_tolerance=args.tolerance if args.tolerance is not None else defaults.get(args.dataset, 0.02),
        unknown_names=args.unknown_names,
        color_format=args.color_format,
        nyu_labeled_mat=args.labeled_mat,
        nyu_register_depth=not args.no_register,
        color_topic=args.color_topic,
        depth_topic=args.depth_topic,
        camera_info_topic=args.camera_info_topic,
    )
    name = args.sequence or (args.source.stem if args.source.is_file() else args.source.resolve().name)
    try:
        convert(
            args.dataset, args.source, args.store, name, load_class_set(args.classes), options, progress=not args.quiet
        )
    except InputError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())

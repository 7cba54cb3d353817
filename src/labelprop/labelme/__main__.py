"""LabelMe round trip from the command line:

    python -m labelprop.labelme export <frame store> <out folder> [--propagated <propagated dir>]
    python -m labelprop.labelme import <frame store> <file.json | folder> ...

export writes one LabelMe JSON per frame (the keyframes' annotations and, with --propagated, every
propagated frame) that carries the frame's colour image (imageData) and points at the store's
colour image from the out folder (imagePath): open it in LabelMe (`labelme <out folder>/<id>.json`),
correct the polygons, save. import makes the saved frames annotated keyframes of the store; the
workflow then re-splits and re-propagates what depends on them.
"""

from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path

from labelprop.classes import load_class_set
from labelprop.errors import InputError
from labelprop.io import FrameStore
from labelprop.io.propagated import PropagatedLabels
from labelprop.labelme.exchange import export_propagated, import_keyframes
from labelprop.labelme.polygons import UNKNOWN_POLICIES


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m labelprop.labelme", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    p.add_argument(
        "--classes",
        default=None,
        help="class set name in config/classes/ or a YAML path (default: the store's class set)",
    )
    sub = p.add_subparsers(dest="command", required=True)
    ex = sub.add_parser("export", help="label maps -> LabelMe JSON per frame")
    ex.add_argument("store", type=Path)
    ex.add_argument("out", type=Path, help="folder to write <frame id>.json into (replaced whole)")
    ex.add_argument("--propagated", type=Path, help="a propagation output folder (propagated/<method>/<variant>)")
    ex.add_argument("--no-keyframes", action="store_true", help="leave the annotated keyframes out")
    ex.add_argument(
        "--min-area", type=int, default=10, help="regions smaller than this many pixels are dropped (default 10)"
    )
    ex.add_argument(
        "--tolerance", type=float, default=0.5, help="polygon simplification tolerance in pixels (default 0.5)"
    )
    im = sub.add_parser("import", help="LabelMe JSON -> annotated keyframes of a frame store")
    im.add_argument("store", type=Path)
    im.add_argument("files", type=Path, nargs="+", help="LabelMe JSON files or folders of them")
    im.add_argument(
        "--unknown-names", choices=UNKNOWN_POLICIES, default="warn", help="object names not in the class set"
    )
    return p


def main(argv=None) -> int:
    args = parser().parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    try:
        store = FrameStore(args.store)
        classes = load_class_set(args.classes or store.meta.class_set)
        if args.command == "export":
            propagated = PropagatedLabels(args.propagated, store.size) if args.propagated else None
            ids = export_propagated(
                store, propagated, classes, args.out, not args.no_keyframes, args.min_area, args.tolerance
            )
            print(f"wrote {len(ids)} LabelMe files to {args.out}")
        else:
            files = [f for p in args.files for f in (sorted(p.glob("*.json")) if p.is_dir() else [p])]
            ids = import_keyframes(args.store, files, classes, args.unknown_names)
            print(f"{store.name}: {len(ids)} frames imported as keyframes: {', '.join(ids)}")
    except InputError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())

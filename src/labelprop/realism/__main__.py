"""Measure sensor statistics of frame stores or real recordings, and write the real reference.

    python -m labelprop.realism STORE [STORE ...] [--frames N] [--json OUT]
    python -m labelprop.realism RECORDING --reference config/realism/reference.yaml --dataset NAME

A STORE is a frame store folder (sequence.json) or a 7-Scenes sequence folder
(frame-NNNNNN.color.jpg|png, .depth.png, .pose.txt), read with the project's 7-Scenes reader.
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from pathlib import Path
from typing import Sequence

from labelprop.errors import InputError
from labelprop.io.atomic import atomic_write_text
from labelprop.realism.comparison import format_value, reference_yaml
from labelprop.realism.statistics import DEFAULT_FRAMES, STATISTICS, SensorStatistics, measure_path


def table_text(stats: Sequence[SensorStatistics]) -> str:
    names = [s.name for s in stats]
    header = [
        "statistic",
        *(names if len(set(names)) == len(names) else [s.where for s in stats]),
    ]  # columns must be told apart
    rows = [[name, *[format_value(s.values[name]) for s in stats]] for name in STATISTICS]
    widths = [max(len(str(r[i])) for r in [header, *rows]) for i in range(len(header))]
    lines = ["  ".join(str(c).ljust(w) for c, w in zip(r, widths)).rstrip() for r in [header, *rows]]
    return "\n".join(lines) + "\n"


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m labelprop.realism",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument(
        "stores", nargs="+", type=Path, metavar="STORE", help="frame store folder or 7-Scenes sequence folder"
    )
    p.add_argument(
        "--frames",
        type=int,
        default=DEFAULT_FRAMES,
        help=f"frames sampled evenly per store for the image statistics (default {DEFAULT_FRAMES})",
    )
    p.add_argument(
        "--json", type=Path, default=None, metavar="OUT", help="also write every value and NaN reason as JSON"
    )
    p.add_argument(
        "--reference",
        type=Path,
        default=None,
        metavar="YAML",
        help="write the one STORE's statistics as the real reference (config/realism/reference.yaml)",
    )
    p.add_argument("--dataset", default=None, help="with --reference: the recording's name and origin, for the record")
    return p


def main(argv=None) -> int:
    args = parser().parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(levelname)s %(message)s")
    try:
        if args.frames < 1:
            raise InputError(None, f"--frames must be at least 1, got {args.frames}")
        stats = [measure_path(path, args.frames) for path in args.stores]  # all measured before anything is written
    except InputError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    print(table_text(stats), end="")
    if args.json is not None:
        atomic_write_text(args.json, json.dumps([s.to_dict() for s in stats], indent=1, sort_keys=True) + "\n")
    if args.reference is not None:
        if len(stats) != 1:
            print("error: --reference takes exactly one STORE (the real recording)", file=sys.stderr)
            return 2
        import datetime
        import shlex

        command = "python -m labelprop.realism " + " ".join(
            shlex.quote(a) for a in (sys.argv[1:] if argv is None else argv)
        )
        date = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d")
        atomic_write_text(args.reference, reference_yaml(stats[0], command, date, args.dataset or str(args.stores[0])))
    return 0


if __name__ == "__main__":
    sys.exit(main())

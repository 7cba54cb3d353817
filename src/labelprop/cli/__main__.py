"""Entry point of the `labelprop` command (also `python -m labelprop.cli`)."""

from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path

from labelprop.cli import export, ingest, review, run, suggest
from labelprop.config.locations import ConfigError
from labelprop.errors import InputError


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="labelprop",
        description=sys.modules["labelprop.cli"].__doc__.split("\n\nOne module")[0],
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument(
        "--directory",
        "-C",
        type=Path,
        default=Path.cwd(),
        help="working folder holding results/ (default: the current folder)",
    )
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for module in (ingest, suggest, run, review, export):
        module.add_parser(sub)
    return p


def main(argv=None) -> int:
    p = parser()
    args, extra = p.parse_known_args(argv)
    # Hydra overrides (key=value) may come after options: `labelprop run NAME -j 1 crf.potts=5`
    if (
        extra
        and getattr(args, "overrides", None) is not None
        and all("=" in e and not e.startswith("-") for e in extra)
    ):
        args.overrides = [*args.overrides, *extra]
    elif extra:
        p.error(f"unrecognized arguments: {' '.join(extra)}")
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    try:
        args.run(args)
    except (InputError, ConfigError, ValueError) as error:
        print(f"labelprop {args.command}: error: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""`labelprop review NAME`: build the review page of the sequence's last run and open it."""

from __future__ import annotations

import webbrowser
from pathlib import Path

from labelprop.calibration.sequence_fit import read_sequence_calibration
from labelprop.classes import ClassSet
from labelprop.cli.project import Project
from labelprop.io import FrameStore
from labelprop.io.propagated import PropagatedLabels
from labelprop.viewer.page import build_page

HELP = """Write results/viewer/NAME/index.html (one file, opens without a server) and open it in the
browser: a frame slider and play button, the propagated labels, confidence, ground truth or the
low-confidence pixels over the colour at adjustable opacity, keyframes and per-frame accuracy on
the timeline. Before the first `labelprop run` it shows the frames and the annotations only.
Frames whose files did not change since the last build are taken from results/viewer/NAME/frame_cache/."""


def add_parser(sub) -> None:
    p = sub.add_parser("review", help="build and open the review page", description=HELP)
    p.add_argument("name", metavar="NAME")
    p.add_argument(
        "overrides", nargs="*", metavar="OVERRIDE", help="Hydra overrides (key=value), e.g. user_labels.unseen=fill"
    )
    p.add_argument("--no-open", action="store_true", help="build the page only")
    p.add_argument("--max-frames", type=int, default=600, help="frames on the page (long videos are sampled)")
    p.add_argument("--width", type=int, default=480, help="frame width on the page in pixels")
    p.set_defaults(run=run)


def build_review(project: Project, config: dict, store: FrameStore, max_frames: int = 600, width: int = 480) -> Path:
    run_dir = project.propagated(config)
    propagated = PropagatedLabels(run_dir, store.size) if (run_dir / "manifest.json").is_file() else None
    classes = ClassSet.from_dict(config["classes"]["propagation"])
    unseen = config["user_labels"]["unseen"]
    path = project.calibration(config)
    calibration = read_sequence_calibration(path) if path.is_file() else None
    return build_page(
        store,
        propagated,
        classes,
        project.viewer,
        max_frames,
        width,
        unseen=unseen,
        calibration=calibration,
        cache_dir=project.viewer / "frame_cache",
    )


def run(args) -> None:
    project = Project(args.name, args.directory)
    config = project.config(args.overrides)
    page = build_review(project, config, FrameStore(project.store(config)), args.max_frames, args.width)
    print(f"review page: {page}")
    if not args.no_open:
        webbrowser.open(page.as_uri())

"""`labelprop suggest NAME --budget N`: the N frames to annotate next, as LabelMe files."""

from __future__ import annotations

import time

from labelprop.cli.poses import sequence_poses
from labelprop.cli.project import Project
from labelprop.io import FrameStore
from labelprop.io.propagated import PropagatedLabels
from labelprop.labelme.annotation_folder import annotated_files, write_stubs
from labelprop.suggest.select import suggest_frames

HELP = """Choose the N frames whose annotation most raises the share of pixels propagation can label:
greedy 3D coverage of what the frames annotated so far do not see, under the way propagation
takes labels from the nearest keyframe before and after each frame, weighted by the last run's
confidence when it is newer than the annotations. Writes an empty LabelMe file per frame into
results/annotations/NAME/ (files already there are kept); open them with `labelme <that folder>`."""


def add_parser(sub) -> None:
    p = sub.add_parser("suggest", help="which frames to annotate next", description=HELP)
    p.add_argument("name", metavar="NAME")
    p.add_argument("--budget", "-n", type=int, required=True, help="how many frames to add")
    p.add_argument(
        "--max-frames", type=int, default=150, help="frames read to measure coverage (long videos are sampled)"
    )
    p.add_argument("--voxel", type=float, default=0.05, help="voxel size in metres of the coverage model")
    p.set_defaults(run=run)


def fresh_confidence(config, project: Project, store: FrameStore, annotations: dict):
    """The last propagation run's confidence, if it is newer than every annotation (else it
    describes other keyframes than the current ones and is ignored)."""
    path = project.propagated(config)
    if not (path / "manifest.json").is_file():
        return None
    run_time = (path / "manifest.json").stat().st_mtime
    if any(p.stat().st_mtime > run_time for p in annotations.values()):
        return None
    propagated = PropagatedLabels(path, store.size)
    frames = set(propagated.frames)
    return lambda frame_id: propagated.confidence(frame_id) if frame_id in frames else None


def run(args) -> None:
    project = Project(args.name, args.directory)
    config = project.config()
    store = FrameStore(project.store(config))
    annotations = annotated_files(project.annotations)
    wanted = set(store.keyframes) | set(annotations)
    annotated = [f for f in store.frame_ids if f in wanted]
    poses = sequence_poses(project, config, store)
    confidence = fresh_confidence(config, project, store, annotations)
    start = time.perf_counter()
    picks = suggest_frames(store, poses, annotated, args.budget, confidence, args.max_frames, args.voxel, progress=True)
    seconds = time.perf_counter() - start
    paths = write_stubs(store, project.annotations, [p.frame_id for p in picks])
    weighting = "last run's confidence" if confidence else "3D coverage of the annotated frames"
    print(
        f"{store.name}: {len(annotated)} frames annotated so far; "
        f"{len(picks)} suggested in {seconds:.1f} s ({weighting}):"
    )
    for pick, path in zip(picks, paths):
        print(f"  {pick.frame_id}  +{100 * pick.share:5.1f} % of measured pixels   {path}")
    if len(picks) < args.budget:
        print(f"  (only {len(picks)}: the other frames add nothing the annotated ones do not already cover)")
    # LabelMe lists the images of the folder it opens and finds each one's JSON in --output
    print(
        f"next: labelme {store.root / 'color'} --output {project.annotations}   (draw polygons, save), "
        f"then: labelprop run {store.name}"
    )

"""`labelprop export NAME --format png|labelme|ply`: the labels of every frame in common formats."""

from __future__ import annotations

import json

import numpy as np
from tqdm import tqdm

from labelprop.classes import ClassSet
from labelprop.cli.project import Project
from labelprop.config.mapping import MappingFeaturesConfig
from labelprop.config.structured import structured
from labelprop.errors import InputError
from labelprop.io import FrameStore, atomic_directory, write_label
from labelprop.io.propagated import PropagatedLabels, write_confidence
from labelprop.labelme.exchange import export_propagated, exported_labels
from labelprop.mapping.fusion import fuse_frames
from labelprop.mapping.map_files import write_labelled_ply
from labelprop.mapping.vote import majority_vote

HELP = """Write the labels of every frame (annotations on keyframes, propagated labels elsewhere:
0 where no keyframe's labels reach the pixel, unless user_labels.unseen=fill) to results/export/NAME/:
png/ (labels/<id>.png indexed with the class colours, confidence/<id>.png 0-255, classes.json: id,
name and colour of every class), labelme/ (one LabelMe JSON per frame carrying its image; copy those
you correct into results/annotations/NAME/ and `labelprop run`), or NAME.ply (the fused frames, one
point per voxel, coloured by class, with a `label` property: the majority vote of the voxel's
pixels)."""


def add_parser(sub) -> None:
    p = sub.add_parser("export", help="write the labels as PNG, LabelMe or a PLY point cloud", description=HELP)
    p.add_argument("name", metavar="NAME")
    p.add_argument(
        "overrides", nargs="*", metavar="OVERRIDE", help="Hydra overrides (key=value), e.g. user_labels.unseen=fill"
    )
    p.add_argument("--format", required=True, choices=["png", "labelme", "ply"])
    p.add_argument("--voxel", type=float, default=0.02, help="ply: voxel size in metres (default 0.02)")
    p.add_argument("--frame-step", type=int, default=5, help="ply: fuse every n-th frame (default 5)")
    p.set_defaults(run=run)


def class_table(classes: ClassSet) -> dict:
    """What a label id means, for tools that read the PNGs without this project's class sets."""
    return {
        "class_set": classes.name,
        "classes": [
            {"id": class_id, "name": name, "color": list(color)}
            for class_id, (name, color) in enumerate(zip(classes.names, classes.colors))
        ],
    }


def export_png(
    store: FrameStore, propagated: PropagatedLabels, classes: ClassSet, out, unseen: str = "unlabelled"
) -> int:
    """labels/<id>.png of every labelled frame (an annotated keyframe's annotation, else the
    propagated labels under `user_labels.unseen`: 0 where no keyframe evidence reaches, by default),
    confidence/<id>.png of the propagated ones (0 where unlabelled), classes.json."""
    sources = exported_labels(store, propagated, unseen=unseen)
    with atomic_directory(out) as tmp:
        (tmp / "labels").mkdir()
        (tmp / "confidence").mkdir()
        (tmp / "classes.json").write_text(json.dumps(class_table(classes), indent=1) + "\n")
        count = 0
        for frame_id in tqdm(store.frame_ids, desc=f"export png {store.name}", unit="frame"):
            source = sources.get(frame_id)
            if source is None:
                continue
            labels = source(frame_id)
            write_label(tmp / "labels" / f"{frame_id}.png", labels, classes.palette)
            if source != store.label:  # propagated: its confidence, none where it is left unlabelled
                confidence = np.where(labels > 0, propagated.confidence(frame_id), 0.0)
                write_confidence(tmp / "confidence" / f"{frame_id}.png", confidence)
            count += 1
    return count


def export_ply(
    store: FrameStore,
    propagated: PropagatedLabels,
    classes: ClassSet,
    poses: dict,
    out,
    voxel: float,
    step: int,
    depth_range: MappingFeaturesConfig,
    unseen: str = "unlabelled",
) -> int:
    """Every pixel of every `step`-th labelled frame (an annotated keyframe's annotation, else the
    propagated labels under `user_labels.unseen`), within the depth range of mapping.features, fused
    into one point per voxel labelled by majority vote."""
    sources = exported_labels(store, propagated, unseen=unseen)
    frames = [f for f in store.frame_ids[::step] if f in sources and f in poses]
    if not frames:
        raise InputError(propagated.root, "no labelled frame with a pose to fuse: run `labelprop run` first")
    fused = fuse_frames(
        ((store.color(f), store.depth_m(f), poses[f]) for f in tqdm(frames, desc=f"fuse {store.name}")),
        store.intrinsics,
        voxel,
        1,
        depth_range,
    )
    stacked = np.stack([sources[f](f).reshape(-1) for f in frames])
    per_pixel = stacked[fused.frame, fused.flat]
    votes = fused.votes(per_pixel, len(classes))
    write_labelled_ply(out, fused.centroid, majority_vote(votes), np.array(classes.palette), classes.names)
    return fused.n_voxels


def run(args) -> None:
    from labelprop.cli.poses import sequence_poses

    project = Project(args.name, args.directory)
    config = project.config(args.overrides)
    store = FrameStore(project.store(config))
    run_dir = project.propagated(config)
    if not (run_dir / "manifest.json").is_file():
        raise InputError(run_dir, f"no propagated labels yet: run `labelprop run {args.name}` first")
    propagated = PropagatedLabels(run_dir, store.size)
    classes = ClassSet.from_dict(config["classes"]["propagation"])
    out = project.exports / args.format
    unseen = config["user_labels"]["unseen"]
    if args.format == "png":
        count = export_png(store, propagated, classes, out, unseen)
        print(f"{store.name}: {count} label maps (and confidence) in {out}")
    elif args.format == "labelme":
        ids = export_propagated(store, propagated, classes, out, annotation_folder=project.annotations, unseen=unseen)
        print(
            f"{store.name}: {len(ids)} LabelMe files in {out} (open one with: labelme {out}/<frame id>.json);\n"
            f"  to correct frames, copy their files into {project.annotations}, fix them in LabelMe, "
            f"then: labelprop run {store.name}"
        )
    else:
        path = project.exports / f"{store.name}.ply"
        features = structured(MappingFeaturesConfig, config["mapping"]["features"], "mapping.features")
        poses = sequence_poses(project, config, store)
        voxels = export_ply(store, propagated, classes, poses, path, args.voxel, args.frame_step, features, unseen)
        print(f"{store.name}: {voxels} labelled points in {path}")

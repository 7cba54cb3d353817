"""Rule mapping_frames: the frames paper 2 maps, their poses in its world frame, and what was estimated."""

import json

from labelprop.config.mapping import MappingFeaturesConfig, MappingFramesConfig
from labelprop.config.structured import structured
from labelprop.io import FrameStore
from labelprop.io.atomic import atomic_write_text
from labelprop.io.tum_trajectory import write_tum_poses
from labelprop.logs import log_to
from labelprop.mapping.frames import gravity_frame, mapped_frames, scaled_step, world_frame, write_frame_subset
from labelprop.segmentation.consistent import poses_for_store

with log_to(snakemake.log[0]) as log:
    store = FrameStore(snakemake.input.store)
    frames = structured(MappingFramesConfig, snakemake.params.frames, "mapping.frames")
    features = structured(MappingFeaturesConfig, snakemake.params.features, "mapping.features")
    poses = poses_for_store(store, snakemake.input.poses)
    kept, motion = mapped_frames(store, poses, frames)
    if frames.gravity == "estimate":
        step = scaled_step(frames.gravity_normal_step, store.intrinsics.width)
        aligned, gravity = gravity_frame(store, kept[:: frames.gravity_frame_stride], kept, poses, features, step)
    else:
        aligned, gravity = world_frame(kept, poses)
    write_frame_subset(store, kept, snakemake.output.store)
    write_tum_poses(snakemake.output.poses, [store.timestamp(f) for f in kept], [aligned[f] for f in kept])
    report = {
        "sequence": store.name,
        "selection": frames.selection,
        "gravity": frames.gravity,
        "frames": len(store.frame_ids),
        "mapped": len(kept),
        "mapped_ids": kept,
        **motion,
        **gravity,
    }
    atomic_write_text(snakemake.output.report, json.dumps(report, indent=1) + "\n")
    log.info(
        "%s: %d of %d frames mapped, %.3f m and %.1f deg apart on average; up error %s deg",
        store.name,
        len(kept),
        len(store.frame_ids),
        motion["mean_translation_m"],
        motion["mean_rotation_deg"],
        gravity["up_error_deg"],
    )

"""Rule propagate_projection: one projection method (labelprop.propagation.propagate) of one
sequence, one variant; where the workflow planned the sequence in keyframe stretches, the
stretches' outputs gathered (labelprop.propagation.stretches)."""

import cv2

from labelprop.io import FrameStore
from labelprop.logs import log_to
from labelprop.propagation.keyframes import scored_frames
from labelprop.propagation.projection_job import ProjectionJob
from labelprop.propagation.stretches import gather_stretches, remove_stale_stretches
from labelprop.split import read_split

cv2.setNumThreads(1)
with log_to(snakemake.log[0]) as log:
    split = read_split(snakemake.input.split)
    if snakemake.input.stretches:
        store = FrameStore(snakemake.input.store)
        frames = gather_stretches(snakemake.input.stretches, snakemake.output[0], store.frame_ids, split["propagate"])
        stale = remove_stale_stretches(snakemake.params.stretch_folder, snakemake.input.stretches)
        log.info(
            "%s: %d frames gathered from %d stretches (%d stale stretches removed)",
            store.name,
            len(frames),
            len(snakemake.input.stretches),
            len(stale),
        )
    else:
        job = ProjectionJob.of_rule(snakemake.input, snakemake.wildcards, snakemake.params)
        targets = scored_frames(
            job.store.frame_ids, split["propagate"], split["evaluate"], snakemake.params.label_every
        )
        job.propagate(split["propagate"], targets, snakemake.output[0])

"""Rule propagate_stretch: one projection method's labels of the frames between two consecutive
propagation keyframes (labelprop.propagation.stretches), which read those two keyframes alone."""

import cv2

from labelprop.logs import log_to
from labelprop.propagation.keyframes import scored_frames
from labelprop.propagation.projection_job import ProjectionJob
from labelprop.propagation.stretches import Stretch, stretch_frames

cv2.setNumThreads(1)
with log_to(snakemake.log[0]):
    stretch = Stretch.parse(snakemake.wildcards.stretch)
    job = ProjectionJob.of_rule(snakemake.input, snakemake.wildcards, snakemake.params)
    frame_ids = job.store.frame_ids
    inside = set(stretch_frames(frame_ids, stretch))
    scored = scored_frames(frame_ids, stretch.bounds, snakemake.params.evaluate, snakemake.params.label_every)
    job.propagate(stretch.bounds, [f for f in scored if f in inside], snakemake.output[0])

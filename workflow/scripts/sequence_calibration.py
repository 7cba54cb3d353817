"""Rule sequence_calibration: ours' confidence calibrated on the sequence's own keyframes, each
propagated from the others (labelprop.calibration.sequence_fit)."""

import cv2

from labelprop.calibration.holdout import holdout_counts_by_keyframe
from labelprop.calibration.sequence_fit import fit_sequence, write_sequence_calibration
from labelprop.logs import log_to
from labelprop.propagation.projection_job import ProjectionJob
from labelprop.propagation.table2_runs import OURS
from labelprop.split import read_split

cv2.setNumThreads(1)
with log_to(snakemake.log[0]) as log:
    variant = snakemake.params.variant
    inputs = snakemake.input
    job = ProjectionJob.read(
        inputs.store, inputs.poses, inputs.superpixels, OURS, variant, snakemake.params.groups, snakemake.params.classes
    )
    per_keyframe = holdout_counts_by_keyframe(
        job.store,
        read_split(inputs.split)["propagate"],
        lambda propagate, targets, out: job.propagate(propagate, targets, out),
    )
    calibration = fit_sequence(per_keyframe, OURS, variant)
    log.info(
        "%s: %d keyframes held out, %d pixels, ECE raw %s, calibrated (leave one keyframe out) %s",
        job.store.name,
        len(calibration.keyframes),
        calibration.pixels,
        calibration.ece_raw,
        calibration.ece_calibrated,
    )
    write_sequence_calibration(snakemake.output[0], calibration)

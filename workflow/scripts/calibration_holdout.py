"""Rule calibration_holdout: each calibrated method's labels of every sequence's propagation
keyframes, each propagated from the others, as right/wrong counts per confidence level. One job
for all sequences: a sequence costs a few frames per method, less than starting a job."""

import cv2

from labelprop.calibration.holdout import holdout_counts
from labelprop.calibration.records import write_holdout
from labelprop.calibration.runners import method_runner
from labelprop.classes import ClassSet
from labelprop.io import FrameStore
from labelprop.io.superpixel_files import read_superpixels
from labelprop.logs import log_to
from labelprop.propagation.config_groups import PropagationSettings
from labelprop.propagation.frame_poses import poses_by_frame
from labelprop.split import read_split

cv2.setNumThreads(1)
with log_to(snakemake.log[0]) as log:
    classes = ClassSet.from_dict(snakemake.params.classes)
    inputs = snakemake.input
    settings = {  # the same groups for every sequence; None for the floors, which read none
        method: PropagationSettings.from_groups(run["groups"]) if run["groups"] is not None else None
        for method, run in snakemake.params.methods.items()
    }
    sequences = {}
    for name, store_path, split_path, poses_path, superpixels_path in zip(
        snakemake.params.sequences, inputs.stores, inputs.splits, inputs.poses, inputs.superpixels
    ):
        store = FrameStore(store_path)
        propagate = read_split(split_path)["propagate"]
        poses = poses_by_frame(poses_path, store)
        superpixels = read_superpixels(superpixels_path, store.size)
        methods = {}
        for method, run in snakemake.params.methods.items():
            runner = method_runner(method, store, poses, superpixels, settings[method], classes.palette)
            counts, held = holdout_counts(store, propagate, runner)
            methods[method] = {"variant": run["variant"], "keyframes": held, "counts": counts}
            log.info("%s %s: %d keyframes held out, %d pixels", name, method, len(held), int(counts.sum()))
        sequences[name] = methods
    write_holdout(snakemake.output[0], sequences)

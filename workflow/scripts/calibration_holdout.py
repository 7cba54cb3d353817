"""Rule calibration_holdout: each calibrated method's labels of the sequence's propagation
keyframes, each propagated from the others, as right/wrong counts per confidence level."""

import cv2

from labelprop.calibration import holdout_counts
from labelprop.calibration.records import write_holdout
from labelprop.calibration.runners import method_runner
from labelprop.classes import ClassSet
from labelprop.io import FrameStore
from labelprop.logs import log_to
from labelprop.propagation.poses import poses_by_frame
from labelprop.split import read_split
from labelprop.superpixels import read_superpixels

cv2.setNumThreads(1)
with log_to(snakemake.log[0]) as log:
    store = FrameStore(snakemake.input.store)
    split = read_split(snakemake.input.split)
    classes = ClassSet.from_dict(snakemake.params.classes)
    poses = poses_by_frame(snakemake.input.poses, store)
    superpixels = read_superpixels(snakemake.input.superpixels, store.size)
    methods = {}
    for method, run in snakemake.params.methods.items():
        runner = method_runner(method, store, poses, superpixels, run["params"], classes.palette)
        counts, held = holdout_counts(store, split["propagate"], runner)
        methods[method] = {"variant": run["variant"], "keyframes": held, "counts": counts}
        log.info("%s %s: %d keyframes held out, %d pixels", store.name, method, len(held), int(counts.sum()))
    write_holdout(snakemake.output[0], store.name, methods)

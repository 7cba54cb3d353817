"""Rule propagate_projection: one projection method (labelprop.propagation.run) of one sequence, one variant."""


import cv2

from labelprop.classes import ClassSet
from labelprop.io import FrameStore
from labelprop.logs import log_to
from labelprop.propagation import propagate_projection
from labelprop.propagation.keyframes import scored_frames
from labelprop.propagation.poses import poses_by_frame
from labelprop.superpixels import read_superpixels
from labelprop.split import read_split

cv2.setNumThreads(1)
with log_to(snakemake.log[0]):
    store = FrameStore(snakemake.input.store)
    split = read_split(snakemake.input.split)
    classes = ClassSet.from_dict(snakemake.params.classes)
    params = snakemake.params.propagation
    method = snakemake.wildcards.projection_method
    targets = scored_frames(store.frame_ids, split["propagate"], split["evaluate"], params["label_every"])
    superpixels = read_superpixels(snakemake.input.superpixels, store.size) if snakemake.input.superpixels else None
    propagate_projection(
        store, split["propagate"], poses_by_frame(snakemake.input.poses, store), superpixels, params,
        classes.palette, snakemake.output[0], poses_path=snakemake.input.poses,
        info={"method": method, "variant": snakemake.wildcards.variant, "classes": classes.name},
        targets=targets, method=method,
    )

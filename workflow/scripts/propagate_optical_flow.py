"""Rule propagate_optical_flow: paper 1's optical-flow baseline on one sequence, one variant."""

import cv2

from labelprop.classes import ClassSet
from labelprop.io import FrameStore
from labelprop.io.superpixel_files import read_superpixels
from labelprop.logs import log_to
from labelprop.propagation.config_groups import PropagationSettings
from labelprop.propagation.optical_flow_run import propagate_optical_flow
from labelprop.split import read_split

cv2.setNumThreads(1)
with log_to(snakemake.log[0]):
    store = FrameStore(snakemake.input.store)
    split = read_split(snakemake.input.split)
    classes = ClassSet.from_dict(snakemake.params.classes)
    propagate_optical_flow(
        store,
        split["propagate"],
        read_superpixels(snakemake.input.superpixels, store.size),
        PropagationSettings.from_groups(snakemake.params.groups),
        classes.palette,
        snakemake.output[0],
        info={"method": "optical_flow", "variant": snakemake.wildcards.variant, "classes": classes.name},
    )

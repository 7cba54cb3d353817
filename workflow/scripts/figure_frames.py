"""Rule figure_frames: a few frames of a sequence, colour / depth / labels side by side."""

from labelprop.classes import ClassSet
from labelprop.figures.frames import frames_figure
from labelprop.io import FrameStore
from labelprop.logs import log_to

with log_to(snakemake.log[0]):
    store = FrameStore(snakemake.input.store)
    classes = ClassSet.from_dict(snakemake.params.classes)
    frames_figure(store, classes, snakemake.params.report["figure_frames"], snakemake.output[0])

"""Rule figure_frames: a few frames of a sequence, colour / depth / labels side by side; a
synthetic sequence beside real 7-Scenes frames when they are on this machine
($LABELPROP_SHARED_DATA, else <project>/../shared/data)."""

from labelprop.classes import ClassSet
from labelprop.figures.input_frames import frames_figure
from labelprop.io import FrameStore
from labelprop.logs import log_to

with log_to(snakemake.log[0]) as logger:
    store = FrameStore(snakemake.input.store)
    classes = ClassSet.from_dict(snakemake.params.classes)
    caption = frames_figure(store, classes, snakemake.params.report["figure_frames"], snakemake.output[0])
    logger.info("%s", caption)

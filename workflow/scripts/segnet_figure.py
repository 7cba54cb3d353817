"""Rule figure_segnet: paper 1's Fig. 6 (RGB, ground truth, predictions of three models)."""

from labelprop.classes import ClassSet
from labelprop.figures.segnet import segnet_figure
from labelprop.io import FrameStore
from labelprop.logs import log_to

with log_to(snakemake.log[0]):
    classes = ClassSet.from_dict(snakemake.params.classes)
    stores = [FrameStore(s) for s in snakemake.input.stores]
    predictions = dict(zip(snakemake.params.models, snakemake.input.predictions))
    segnet_figure(stores, predictions, classes, snakemake.params.figure_frames, snakemake.output[0])

"""Rule figure_propagation: Fig. 4-style strip for one test sequence."""

from labelprop.classes import ClassSet
from labelprop.figures.propagation import propagation_figure
from labelprop.io import FrameStore
from labelprop.io.propagated import PropagatedLabels
from labelprop.logs import log_to
from labelprop.split import read_split

with log_to(snakemake.log[0]):
    store = FrameStore(snakemake.input.store)
    classes = ClassSet.from_dict(snakemake.params.classes)
    runs = {
        name: PropagatedLabels(path, store.size) for name, path in zip(snakemake.params.methods, snakemake.input.runs)
    }
    evaluate = read_split(snakemake.input.split)["evaluate"]
    propagation_figure(store, classes, runs, evaluate, snakemake.params.frames, snakemake.output[0])

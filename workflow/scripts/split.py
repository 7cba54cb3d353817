"""Rule split: choose propagation and evaluation keyframes of one sequence."""

from labelprop.io import FrameStore
from labelprop.logs import log_to
from labelprop.propagation.variant import read_float
from labelprop.split import split_keyframes, write_split

with log_to(snakemake.log[0]) as log:
    store = FrameStore(snakemake.input.store)
    ratio = read_float(snakemake.wildcards.ratio)  # the file name spells it as variant names do
    split = split_keyframes(store.keyframes, ratio, snakemake.params.seed, store.name, store.meta.evaluation_only)
    log.info("%s: %d propagate, %d evaluate", store.name, len(split["propagate"]), len(split["evaluate"]))
    write_split(snakemake.output[0], split)

"""Rule split: choose propagation and evaluation keyframes of one sequence."""

from labelprop.io import FrameStore
from labelprop.logs import log_to
from labelprop.split import split_keyframes, write_split

with log_to(snakemake.log[0]) as log:
    store = FrameStore(snakemake.input.store)
    ratio = float(snakemake.wildcards.ratio)
    split = split_keyframes(store.keyframes, ratio, snakemake.params.seed, store.name, store.meta.evaluation_only)
    log.info("%s: %d propagate, %d evaluate", store.name, len(split["propagate"]), len(split["evaluate"]))
    write_split(snakemake.output[0], split)

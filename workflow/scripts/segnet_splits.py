"""Rule segnet_trainsets: paper 1's five SegNet training sets over the training sequences, as file lists."""

import dataclasses
import json

from labelprop.config.segnet import TrainsetsConfig
from labelprop.config.structured import structured
from labelprop.io import FrameStore, atomic_write_text
from labelprop.logs import log_to
from labelprop.nets.trainsets import TrainingSequence, build_training_sets, trainsets_to_json
from labelprop.split import read_split

with log_to(snakemake.log[0]) as log:
    params = structured(TrainsetsConfig, snakemake.params.sets, "segnet.sets")
    sequences = [
        TrainingSequence(FrameStore(store), read_split(split)["propagate"], prop)
        for store, split, prop in zip(snakemake.input.stores, snakemake.input.splits, snakemake.input.propagated)
    ]
    sets = build_training_sets(sequences, params.prop_small_seed, params.prop_large_every)
    for name, samples in sets.items():
        log.info("%s: %d images", name, len(samples))
    settings = {**dataclasses.asdict(params), "sequences": [s.store.name for s in sequences]}
    atomic_write_text(snakemake.output[0], json.dumps(trainsets_to_json(sets, settings), indent=1) + "\n")

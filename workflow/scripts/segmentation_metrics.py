"""Rule segmentation_metrics: Table 1 metrics of both segmentations of one sequence."""

import json

from labelprop.evaluation.mapping_table1 import score_sequence
from labelprop.io import FrameStore
from labelprop.io.atomic import atomic_write_text
from labelprop.logs import log_to
from labelprop.segmentation import read_segments

with log_to(snakemake.log[0]):
    store = FrameStore(snakemake.input.store)
    metrics = snakemake.params.segmentation["metrics"]
    scores = {
        method: score_sequence(store, read_segments(path), metrics)
        for method, path in (("streamgbh", snakemake.input.streamgbh), ("consistent", snakemake.input.consistent))
    }
    atomic_write_text(snakemake.output[0], json.dumps(scores, indent=1) + "\n")

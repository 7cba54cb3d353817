"""Rule segmentation_metrics: Table 1 metrics of every segmentation of one sequence."""

import json

from labelprop.config.segmentation import SegmentationConfig
from labelprop.config.structured import structured
from labelprop.evaluation.mapping_table1 import METHODS, score_sequences
from labelprop.io import FrameStore
from labelprop.io.atomic import atomic_write_text
from labelprop.logs import log_to
from labelprop.segmentation.consistent import poses_for_store
from labelprop.segmentation.segment_files import read_segments

with log_to(snakemake.log[0]):
    store = FrameStore(snakemake.input.store)
    settings = structured(SegmentationConfig, snakemake.params.segmentation, "segmentation")
    sequences = {method: read_segments(snakemake.input[method]) for method in METHODS}
    scores = score_sequences(store, sequences, settings, poses_for_store(store, snakemake.input.poses))
    atomic_write_text(snakemake.output[0], json.dumps(scores, indent=1) + "\n")

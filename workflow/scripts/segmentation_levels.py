"""Rule segmentation_levels: Table 1 metrics of every StreamGBH hierarchy level of one sequence."""

import json

from labelprop.config.segmentation import SegmentationConfig
from labelprop.config.structured import structured
from labelprop.evaluation.level_curve import level_scores
from labelprop.io import FrameStore
from labelprop.io.atomic import atomic_write_text
from labelprop.logs import log_to
from labelprop.segmentation.consistent import poses_for_store

with log_to(snakemake.log[0]):
    store = FrameStore(snakemake.input.store)
    settings = structured(SegmentationConfig, snakemake.params.segmentation, "segmentation")
    rows = level_scores(store, settings, poses_for_store(store, snakemake.input.poses))
    atomic_write_text(snakemake.output[0], json.dumps(rows, indent=1) + "\n")

"""Rule segmentation_streamgbh: the StreamGBH baseline at the levels matched to ours on segments
per frame and on total supervoxels."""

import json

from labelprop.config.segmentation import SegmentationConfig
from labelprop.config.structured import structured
from labelprop.io import FrameStore
from labelprop.io.atomic import atomic_write_text
from labelprop.logs import log_to
from labelprop.segmentation.segment_files import read_segments, write_segments
from labelprop.segmentation.streamgbh import streamgbh_sequences

with log_to(snakemake.log[0]) as log:
    store = FrameStore(snakemake.input.store)
    settings = structured(SegmentationConfig, snakemake.params.segmentation, "segmentation")
    ours = read_segments(snakemake.input.consistent)
    target, target_total = ours.mean_segments_per_frame(), ours.segments_total()
    sequences, summary = streamgbh_sequences(store, settings.streamgbh, target, target_total)
    log.info(
        "%s: level %d, %.1f segments per frame (ours %.1f); level %d, %d supervoxels (ours %d)",
        store.name,
        summary["level"],
        sequences["streamgbh"].mean_segments_per_frame(),
        target,
        summary["total_level"],
        sequences["streamgbh_total"].segments_total(),
        target_total,
    )
    write_segments(snakemake.output.segments, sequences["streamgbh"])
    write_segments(snakemake.output.segments_total, sequences["streamgbh_total"])
    atomic_write_text(snakemake.output.summary, json.dumps(summary, indent=1) + "\n")

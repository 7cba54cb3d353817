"""Rule segmentation_streamgbh: the StreamGBH baseline at a segment count comparable to ours."""

import json

from labelprop.io import FrameStore
from labelprop.io.atomic import atomic_write_text
from labelprop.logs import log_to
from labelprop.segmentation import read_segments, write_segments
from labelprop.segmentation.streamgbh import streamgbh_sequence

with log_to(snakemake.log[0]) as log:
    store = FrameStore(snakemake.input.store)
    target = read_segments(snakemake.input.consistent).mean_segments_per_frame()
    sequence, summary = streamgbh_sequence(store, snakemake.params.segmentation["streamgbh"], target)
    log.info("%s: level %d, %.1f segments per frame (ours %.1f)", store.name, summary["level"], sequence.mean_segments_per_frame(), target)
    write_segments(snakemake.output.segments, sequence)
    atomic_write_text(snakemake.output.summary, json.dumps(summary, indent=1) + "\n")

"""Rule segmentation_consistent: temporally consistent segments of one sequence (paper 2, section 3)."""

from labelprop.io import FrameStore
from labelprop.logs import log_to
from labelprop.segmentation import poses_for_store, segment_sequence, write_segments

with log_to(snakemake.log[0]) as log:
    store = FrameStore(snakemake.input.store)
    sequence = segment_sequence(store, poses_for_store(store, snakemake.input.poses), snakemake.params.segmentation)
    log.info("%s: %.1f segments per frame, %d ids", store.name, sequence.mean_segments_per_frame(), len(set(sequence.origin[:, 1].tolist())))
    write_segments(snakemake.output[0], sequence)

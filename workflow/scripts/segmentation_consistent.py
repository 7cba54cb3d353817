"""Rule segmentation_consistent: temporally consistent segments of one sequence (paper 2, section 3)
and, from the same per-frame segments, the two controls of Table 1."""

from labelprop.config.segmentation import SegmentationConfig
from labelprop.config.structured import structured
from labelprop.io import FrameStore
from labelprop.logs import log_to
from labelprop.segmentation.consistent import poses_for_store, segment_sequences
from labelprop.segmentation.segment_files import write_segments

with log_to(snakemake.log[0]) as log:
    store = FrameStore(snakemake.input.store)
    settings = structured(SegmentationConfig, snakemake.params.segmentation, "segmentation")
    sequences = segment_sequences(store, poses_for_store(store, snakemake.input.poses), settings)
    for method, sequence in sequences.items():
        log.info(
            "%s %s: %.1f segments per frame, %d ids",
            store.name,
            method,
            sequence.mean_segments_per_frame(),
            len(set(sequence.origin[:, 1].tolist())),
        )
        write_segments(snakemake.output[method], sequence)

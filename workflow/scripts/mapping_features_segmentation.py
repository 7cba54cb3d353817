"""Rule mapping_features_segmentation: segment features of one more segmentation of a sequence
(the ablation's), on the floor height of the sequence's own features."""

from labelprop.classes import ClassSet
from labelprop.config.mapping import MappingFeaturesConfig
from labelprop.config.structured import structured
from labelprop.io import FrameStore
from labelprop.logs import log_to
from labelprop.segmentation.consistent import poses_for_store
from labelprop.segmentation.segment_files import read_segments
from labelprop.semantics.sequence import read_features, segmentation_table, write_segment_table

with log_to(snakemake.log[0]) as log:
    store = FrameStore(snakemake.input.store)
    floor = read_features(snakemake.input.features).floor_height
    table = segmentation_table(
        store,
        poses_for_store(store, snakemake.input.poses),
        read_segments(snakemake.input.segments),
        structured(MappingFeaturesConfig, snakemake.params.features, "mapping.features"),
        floor,
        len(ClassSet.from_dict(snakemake.params.classes)),
    )
    log.info("%s %s: %d segments", store.name, snakemake.wildcards.segmentation, len(table.frame))
    write_segment_table(snakemake.output[0], table)

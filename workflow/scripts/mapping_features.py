"""Rule mapping_features: features of the independent and the consistent segments of a sequence."""

from labelprop.classes import ClassSet
from labelprop.config.mapping import MappingFeaturesConfig
from labelprop.config.structured import structured
from labelprop.io import FrameStore
from labelprop.logs import log_to
from labelprop.segmentation.consistent import poses_for_store
from labelprop.segmentation.segment_files import read_segments
from labelprop.semantics.sequence import sequence_features, write_features

with log_to(snakemake.log[0]) as log:
    store = FrameStore(snakemake.input.store)
    classes = ClassSet.from_dict(snakemake.params.classes)
    data = sequence_features(
        store,
        poses_for_store(store, snakemake.input.poses),
        read_segments(snakemake.input.segments),
        structured(MappingFeaturesConfig, snakemake.params.features, "mapping.features"),
        snakemake.params.felzenszwalb,
        len(classes),
    )
    log.info(
        "%s: floor at z = %.3f m, %s segments",
        store.name,
        data.floor_height,
        {k: len(t.frame) for k, t in data.tables.items()},
    )
    write_features(snakemake.output[0], data)

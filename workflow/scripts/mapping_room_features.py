"""Rule mapping_room_features: independent-segment features of a room that only trains the classifier."""

from labelprop.classes import ClassSet
from labelprop.config.mapping import MappingFeaturesConfig
from labelprop.config.structured import structured
from labelprop.io import FrameStore
from labelprop.logs import log_to
from labelprop.segmentation.consistent import poses_for_store
from labelprop.semantics.sequence import room_features, write_features

with log_to(snakemake.log[0]) as log:
    store = FrameStore(snakemake.input.store)
    classes = ClassSet.from_dict(snakemake.params.classes)
    data = room_features(
        store,
        poses_for_store(store, snakemake.input.poses),
        structured(MappingFeaturesConfig, snakemake.params.features, "mapping.features"),
        snakemake.params.felzenszwalb,
        len(classes),
        snakemake.params.frame_stride,
    )
    counts = {c: int((data.tables["independent"].gt == k).sum()) for k, c in enumerate(classes.names) if k}
    log.info("%s: %d training segments, per class %s", store.name, len(data.tables["independent"].frame), counts)
    write_features(snakemake.output[0], data)

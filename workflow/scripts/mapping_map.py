"""Rule mapping_map: the baseline, dense-CRF and ORACLE semantic maps of a sequence, PLY exports, metrics."""

from labelprop.classes import ClassSet
from labelprop.config.mapping import MappingConfig
from labelprop.config.structured import structured
from labelprop.io import FrameStore
from labelprop.logs import log_to
from labelprop.mapping.map_scene import map_sequence
from labelprop.segmentation.consistent import poses_for_store
from labelprop.segmentation.segment_files import read_segments
from labelprop.semantics.classifier import load_classifier
from labelprop.semantics.sequence import read_features

with log_to(snakemake.log[0]) as log:
    store = FrameStore(snakemake.input.store)
    metrics = map_sequence(
        store,
        poses_for_store(store, snakemake.input.poses),
        read_features(snakemake.input.features),
        read_segments(snakemake.input.segments),
        load_classifier(snakemake.input.classifier),
        structured(MappingConfig, snakemake.params.mapping, "mapping"),
        ClassSet.from_dict(snakemake.params.classes),
        snakemake.params.n_scenes,
        snakemake.output,
    )
    log.info(
        "%s: %d voxels, baseline %.4f, ours %.4f, dense CRF %.3f s",
        store.name,
        metrics["voxels"],
        metrics["baseline"],
        metrics["ours"],
        metrics["crf_seconds"],
    )

"""Rule mapping_figure: Fig. 4, rendered views of the baseline and dense-CRF maps of a scene."""

from labelprop.classes import ClassSet
from labelprop.config.mapping import MappingConfig
from labelprop.config.structured import structured
from labelprop.figures.maps import map_figure
from labelprop.io import FrameStore
from labelprop.logs import log_to
from labelprop.mapping.map_files import read_map_arrays
from labelprop.segmentation.consistent import poses_for_store

with log_to(snakemake.log[0]):
    store = FrameStore(snakemake.input.store)
    map_figure(
        read_map_arrays(snakemake.input.arrays),
        poses_for_store(store, snakemake.input.poses),
        store.frame_ids,
        ClassSet.from_dict(snakemake.params.classes),
        structured(MappingConfig, snakemake.params.mapping, "mapping"),
        store.intrinsics,
        snakemake.output[0],
        store.name,
    )

"""Rule mapping_fused: a scene's voxel fusion and its voxels' truth, which all its evidence files share."""

from labelprop.classes import ClassSet
from labelprop.config.mapping import MappingFeaturesConfig
from labelprop.config.structured import structured
from labelprop.io import FrameStore
from labelprop.logs import log_to
from labelprop.mapping.ablation import fuse_with_truth
from labelprop.mapping.evidence import write_fused
from labelprop.segmentation.consistent import poses_for_store

with log_to(snakemake.log[0]) as log:
    store = FrameStore(snakemake.input.store)
    fused, truth = fuse_with_truth(
        store,
        poses_for_store(store, snakemake.input.poses),
        snakemake.params.voxel_size,
        snakemake.params.pixel_stride,
        structured(MappingFeaturesConfig, snakemake.params.features, "mapping.features"),
        len(ClassSet.from_dict(snakemake.params.classes)),
    )
    log.info("%s: %d voxels from %d fused pixels", store.name, fused.n_voxels, len(fused.voxel))
    write_fused(snakemake.output[0], fused, truth)

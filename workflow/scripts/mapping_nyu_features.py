"""Rule mapping_nyu_features: segments and features of NYU v2's labelled training and test images."""

from labelprop.classes import ClassSet
from labelprop.config.mapping import MappingFeaturesConfig
from labelprop.config.structured import structured
from labelprop.logs import log_to
from labelprop.semantics.nyu_labelled import labelled_set_features, write_labelled_set

with log_to(snakemake.log[0]) as log:
    data = labelled_set_features(
        snakemake.input.mat,
        snakemake.input.splits,
        ClassSet.from_dict(snakemake.params.classes),
        snakemake.params.felzenszwalb,
        structured(MappingFeaturesConfig, snakemake.params.features, "mapping.features"),
        snakemake.params.image_stride,
    )
    log.info(
        "NYU labelled set: %d training segments from %d images, %d test segments from %d images",
        len(data.train_labels),
        len(set(data.train_image.tolist())),
        len(data.test_image),
        len(set(data.test_image.tolist())),
    )
    write_labelled_set(snakemake.output[0], data)

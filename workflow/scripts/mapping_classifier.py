"""Rule mapping_classifier: the probabilistic SVM that labels one scene's segments."""

from labelprop.classes import ClassSet
from labelprop.config.mapping import MappingClassifierConfig
from labelprop.config.structured import structured
from labelprop.logs import log_to
from labelprop.semantics.classifier import save_classifier, train_classifier
from labelprop.semantics.sequence import read_features
from labelprop.semantics.training_sets import effective_protocol, training_set

with log_to(snakemake.log[0]) as log:
    params = structured(MappingClassifierConfig, snakemake.params.classifier, "mapping.classifier")
    scenes = {name: read_features(path) for name, path in zip(snakemake.params.scenes, snakemake.input.features)}
    protocol = effective_protocol(params.protocol, len(scenes))
    features, labels = training_set(scenes, snakemake.wildcards.sequence, params.protocol, params.train_frame_stride)
    classifier = train_classifier(features, labels, len(ClassSet.from_dict(snakemake.params.classes)) - 1, params)
    log.info(
        "%s: protocol %s, %d training segments, classes %s",
        snakemake.wildcards.sequence,
        protocol,
        int((labels > 0).sum()),
        classifier.trained_classes.tolist(),
    )
    save_classifier(snakemake.output[0], classifier)

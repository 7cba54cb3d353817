"""Rule mapping_nyu_classifier: the SVM of NYU v2's training images, scored on its test images."""

import json

from labelprop.classes import ClassSet
from labelprop.config.mapping import MappingClassifierConfig
from labelprop.config.structured import structured
from labelprop.evaluation.mapping_table2 import pixel_accuracy
from labelprop.io.atomic import atomic_write_text
from labelprop.logs import log_to
from labelprop.semantics.classifier import save_classifier, train_classifier
from labelprop.semantics.nyu_labelled import held_out_confusion, read_labelled_set

with log_to(snakemake.log[0]) as log:
    data = read_labelled_set(snakemake.input.features)
    n_labels = len(ClassSet.from_dict(snakemake.params.classes)) - 1
    params = structured(MappingClassifierConfig, snakemake.params.classifier, "mapping.classifier")
    classifier = train_classifier(data.train_features, data.train_labels, n_labels, params)
    confusion = held_out_confusion(classifier, data)
    metrics = {
        "protocol": "nyu_labelled",
        "test_images": len(set(data.test_image.tolist())),
        "train_images": len(set(data.train_image.tolist())),
        "confusion": confusion.tolist(),
    }
    log.info(
        "NYU test images: pixel accuracy %.4f, trained classes %s",
        pixel_accuracy(confusion),
        classifier.trained_classes.tolist(),
    )
    save_classifier(snakemake.output.classifier, classifier)
    atomic_write_text(snakemake.output.metrics, json.dumps(metrics, indent=1) + "\n")

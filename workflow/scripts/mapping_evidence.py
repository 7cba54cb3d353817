"""Rule mapping_evidence: one segmentation's scores summed into the voxels of a sequence's map."""

import numpy as np

from labelprop.classes import ClassSet
from labelprop.config.mapping import MappingTransferConfig
from labelprop.config.structured import structured
from labelprop.logs import log_to
from labelprop.mapping.ablation import segment_scores
from labelprop.mapping.evidence import read_fused, variant_evidence, write_evidence
from labelprop.segmentation.segment_files import read_segments
from labelprop.semantics.classifier import load_classifier
from labelprop.semantics.sequence import read_features, read_segment_table

with log_to(snakemake.log[0]) as log:
    segments, scores = snakemake.wildcards.segments, snakemake.wildcards.scores
    transfer = (
        structured(MappingTransferConfig, snakemake.params.transfer, "mapping.transfer")
        if scores == "transferred"
        else None
    )
    n_labels = len(ClassSet.from_dict(snakemake.params.classes)) - 1
    features = read_features(snakemake.input.features)
    if segments == "independent":
        labels, table, inherited = features.independent_labels, features.tables["independent"], None
    else:
        segmented = read_segments(snakemake.input.segments)
        labels = segmented.labels
        table = features.tables["consistent"] if segments == "consistent" else read_segment_table(snakemake.input.table)
        inherited = [segmented.inherited(k).astype(np.int64) for k in range(len(segmented.frame_ids))]
    classifier = load_classifier(snakemake.input.classifier) if scores != "oracle" else None
    if classifier is not None and classifier.n_labels != n_labels:
        raise ValueError(
            f"{snakemake.input.classifier}: a classifier of {classifier.n_labels} classes for a class set of {n_labels}"
        )
    frame_scores = segment_scores(scores, table, classifier, inherited, transfer, n_labels)
    fused, truth = read_fused(snakemake.input.fused)
    if len(frame_scores) != len(labels) or int(fused.frame.max(initial=-1)) >= len(labels):
        raise ValueError(f"{snakemake.input.fused}: fused from other frames than the segments; re-run mapping_fused")
    evidence = variant_evidence(fused, truth, labels, frame_scores, n_labels, snakemake.params.probability_floor)
    log.info("%s %s-%s: %d voxels", snakemake.wildcards.sequence, segments, scores, len(evidence.count))
    write_evidence(snakemake.output[0], evidence)

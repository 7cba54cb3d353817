"""Rule mapping_cell: one fusion of one cached voxel evidence, scored against the voxels' truth."""

import json

import numpy as np

from labelprop.config.mapping import MappingCrfConfig
from labelprop.config.structured import structured
from labelprop.io.atomic import atomic_write_text
from labelprop.logs import log_to
from labelprop.mapping.evidence import read_evidence
from labelprop.mapping.labelling import label_voxels, voxel_accuracy

with log_to(snakemake.log[0]) as log:
    fusion = snakemake.wildcards.fusion
    crf = None if fusion == "vote" else structured(MappingCrfConfig, snakemake.params.crf, "mapping.crf")
    evidence = read_evidence(snakemake.input[0])
    labels, seconds = label_voxels(evidence, fusion, crf)
    metrics = {
        "accuracy": voxel_accuracy(evidence.truth, labels),
        "voxels": int(len(labels)),
        "voxels_with_truth": int(np.sum(evidence.truth > 0)),
        "truth_counts": np.bincount(evidence.truth, minlength=evidence.n_labels + 1).tolist(),
        "crf_seconds": seconds,
    }
    log.info(
        "%s: accuracy %.4f over %d voxels, dense CRF %.3f s",
        snakemake.output[0],
        metrics["accuracy"],
        metrics["voxels"],
        seconds,
    )
    atomic_write_text(snakemake.output[0], json.dumps(metrics, indent=1) + "\n")

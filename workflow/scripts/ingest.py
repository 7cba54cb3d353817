"""Rule ingest: read one sequence into the frame store; for a synthetic scene, annotate its
rendered frames (rule render) as a LabelMe annotator would."""

from labelprop.classes import ClassSet
from labelprop.datasets.generate import annotate_synthetic_store
from labelprop.datasets.ingest import ingest_sequence
from labelprop.logs import log_to

with log_to(snakemake.log[0]):
    params = snakemake.params
    if params.rendered:
        annotate_synthetic_store(
            snakemake.input[0], snakemake.output[0], params.spec, params.dataset, ClassSet.from_dict(params.classes)
        )
    else:
        ingest_sequence(params.dataset, params.spec, params.classes, snakemake.output[0])

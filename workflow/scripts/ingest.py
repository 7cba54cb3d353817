"""Rule ingest: render or read one sequence into the frame store."""

from labelprop.datasets.ingest import ingest_sequence
from labelprop.logs import log_to

with log_to(snakemake.log[0]):
    ingest_sequence(snakemake.params.dataset, snakemake.params.spec, snakemake.params.classes, snakemake.output[0])

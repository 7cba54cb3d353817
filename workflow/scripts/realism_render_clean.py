"""Rule render_clean: one short sequence of the clean synthetic world (SyntheticSettings'
defaults at the experiment's size), the baseline column of the sensor realism table."""

from labelprop.classes import ClassSet
from labelprop.datasets.generate import write_synthetic_sequence
from labelprop.logs import log_to

with log_to(snakemake.log[0]):
    write_synthetic_sequence(
        snakemake.output[0],
        snakemake.params.spec,
        snakemake.params.dataset,
        ClassSet.from_dict(snakemake.params.classes),
    )

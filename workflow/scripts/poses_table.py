"""Rule poses_table: ATE and RPE of every estimated trajectory against ground truth, one table."""

from labelprop.logs import log_to
from labelprop.poses.error_table import poses_table

with log_to(snakemake.log[0]):
    poses_table(snakemake.params.sequences, list(snakemake.input), *snakemake.output)

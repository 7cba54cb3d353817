"""Rule speed_table: seconds per frame and peak memory per stage from the run's benchmark files
(labelprop.studies.speed)."""

from pathlib import Path

from labelprop.logs import log_to
from labelprop.reporting.report_html import write_table_html
from labelprop.studies.speed import write_speed_table

with log_to(snakemake.log[0]):
    results = Path(snakemake.output.csv).parents[1]
    write_speed_table(results)
    write_table_html(snakemake.output.csv, snakemake.output.md, snakemake.output.html)

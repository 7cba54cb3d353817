"""Rule report_table: a result table (CSV + Markdown) as an HTML page for the report."""

from labelprop.logs import log_to
from labelprop.reporting.report_html import write_table_html

with log_to(snakemake.log[0]):
    write_table_html(snakemake.input.csv, snakemake.input.md, snakemake.output[0])

"""What turns a run into pages: the run's summary, the README's front-page block, the generated
blocks of docs/ and the HTML pages of Snakemake's report. The top of the library: it reads
tables and artifacts and writes text, never arrays."""

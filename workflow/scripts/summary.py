"""Rule summary: results/summary.md, the headline rows of every table and where they came from."""

from pathlib import Path

from labelprop.io.atomic import atomic_write_text
from labelprop.logs import log_to
from labelprop.reporting.machine import machine_description
from labelprop.reporting.summary import git_state, summary_markdown

with log_to(snakemake.log[0]) as log:
    repo = Path(snakemake.scriptdir).resolve().parents[1]  # workflow/scripts -> the checkout
    git = git_state(repo)
    markdown = {Path(md).stem: md for md in snakemake.input.md}  # titles; a table may come without one
    text = summary_markdown(
        [(csv, markdown.get(Path(csv).stem)) for csv in snakemake.input.csv],
        snakemake.params.experiment,
        list(snakemake.params.overrides),
        dict(snakemake.params.settings),
        snakemake.params.threads,
        git,
        list(snakemake.params.sequences),
        machine_description(),
    )
    atomic_write_text(snakemake.output[0], text)
    log.info("%d tables summarised; commit %s, dirty %s", len(snakemake.input.csv), git["commit"], git["dirty"])

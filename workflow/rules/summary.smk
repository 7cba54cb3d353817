# summary: the headline rows of every table `all` builds, with the config and git commit they
# came from, in results/summary.md (`make docs` copies it into docs/results.md).

from labelprop.config.command_line import command_line_overrides
from labelprop.job_environment import job_threads
from labelprop.reporting.summary import key_settings as _key_settings


def summary_tables(kind):
    """The .csv (or .md, where `all` builds one) of every table the stages build (common.smk)."""
    targets = stage_targets()
    paths = [table_file(stem, kind) for stem in table_stems(targets)]
    return paths if kind == "csv" else sorted(set(paths) & set(targets))


rule summary:
    input:
        csv=lambda w: summary_tables("csv"),
        md=lambda w: summary_tables("md"),
    output:
        summary_file(),
    params:
        experiment=CFG["experiment"]["name"],
        overrides=command_line_overrides(config),
        sequences=SEQUENCES,
        threads=job_threads() or None,  # LABELPROP_THREADS (labelprop.job_environment)
        # only the settings the page prints: the whole config would rerun it on every edit
        settings=_key_settings(CFG),
    log:
        log_file("summary", "summary"),
    benchmark:
        bench_file("summary", "summary")
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/summary.py"

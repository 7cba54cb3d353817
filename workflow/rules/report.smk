# report: figures a person looks at, HTML pages of every result table, and the captions that
# `snakemake --report results/report.html` gathers (workflow/report/).


from pathlib import Path as _Path

import yaml as _yaml

report: "../report/workflow.rst"


# Each result table's report category, rule, config groups and description; other tables share one entry.
with open(_Path(workflow.basedir) / "workflow" / "report" / "tables.yaml") as _tables:
    REPORT_TABLES = _yaml.safe_load(_tables)
OTHER_TABLE = {"category": "Other tables", "subcategory": "Tables", "rule": "see the log", "groups": "see the log"}


def table_entry(stem):
    return REPORT_TABLES.get(stem, {**OTHER_TABLE, "description": f"Result table {stem}."})


rule figure_frames:
    input:
        store=lambda w: store_dir(w.sequence),
    output:
        report(frames_figure_file(), caption="../report/figure_frames.rst",
               category="Data", subcategory="Frames"),
    params:
        report=stage_params("report"),
        classes=lambda w: class_set_for(w.sequence),
    log:
        log_file("report", "frames-{sequence}"),
    benchmark:
        bench_file("report", "frames-{sequence}")
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/figure_frames.py"


rule report_table:
    input:
        csv=table_file("{stem}", "csv"),
        md=table_file("{stem}", "md"),
    output:
        report(report_table_page(), caption="../report/table.rst",
               category=lambda w: table_entry(w.stem)["category"], subcategory=lambda w: table_entry(w.stem)["subcategory"]),
    params:
        description=lambda w: table_entry(w.stem)["description"],
        rule=lambda w: table_entry(w.stem)["rule"],
        groups=lambda w: table_entry(w.stem)["groups"],
    log:
        log_file("report", "table-{stem}"),
    benchmark:
        bench_file("report", "table-{stem}")
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/report_table.py"


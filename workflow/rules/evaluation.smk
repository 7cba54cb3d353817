# evaluation: the metric tables of both papers.


rule table1:
    input:
        stores=[store_dir(s) for s in PROP_SEQUENCES],
        splits=[split_file(s) for s in PROP_SEQUENCES],
    output:
        table_files("propagation_table1"),
    params:
        specs=[PROP_SPECS[s] for s in PROP_SEQUENCES],
        split=stage_params("split"),
    log:
        log_file("evaluation", "table1"),
    benchmark:
        bench_file("evaluation", "table1")
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/table1.py"


ALL_TARGETS += table_files("propagation_table1")

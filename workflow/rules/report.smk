# report: figures a person looks at, and (later) the HTML report.


rule figure_frames:
    input:
        store=lambda w: store_dir(w.sequence),
    output:
        f"{RESULTS}/figures/frames/{{sequence}}.png",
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


ALL_TARGETS += [f"{RESULTS}/figures/frames/{s}.png" for s in SEQUENCES]

# poses: camera-to-world trajectory per sequence, under poses/<method>.txt.


rule poses_gt:
    input:
        store=lambda w: store_dir(w.sequence),
    output:
        f"{RESULTS}/{DATASET}/{{sequence}}/poses/gt.txt",
    log:
        log_file("poses", "{sequence}-gt"),
    benchmark:
        bench_file("poses", "{sequence}-gt")
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/poses_gt.py"

# superpixels: one .npz of uint16 id maps per sequence and method (labelprop.io.superpixel_files).


rule superpixels:
    input:
        store=lambda w: frames_dir(w.sequence),  # frames only: no label is read
    output:
        directory(superpixels_dir("{sequence}", "{method}")),
    wildcard_constraints:
        method="slic|felzenszwalb|planes",
    params:
        superpixels=lambda w: {**stage_params("superpixels"), "method": w.method},
    log:
        log_file("superpixels", "{sequence}-{method}"),
    benchmark:
        bench_file("superpixels", "{sequence}-{method}")
    resources:
        mem_mb=2000,
        runtime=30,
    script:
        "../scripts/superpixels.py"

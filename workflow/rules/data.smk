# data: render (synthetic) or ingest (real) each sequence into the frame store; split keyframes.
# A rendered scene is rendered without annotations (frames_dir) and annotated by ingest, so an
# edit of dataset.annotation reruns neither the render nor the stages that read frames only.


rule render:
    output:
        directory(rendered_frames_dir("{sequence}")),
    params:
        dataset={k: v for k, v in stage_params("dataset").items() if k != "annotation"},
        spec=lambda w: SPECS[w.sequence],
        classes=lambda w: class_set_for(w.sequence),
        annotated=False,
    log:
        log_file("render", "{sequence}"),
    benchmark:
        bench_file("render", "{sequence}")
    resources:
        mem_mb=2000,
        runtime=60,
    script:
        "../scripts/render.py"


rule ingest:
    input:
        # a rendered scene's frames; a missing public sequence is fetched first (download.smk)
        lambda w: frames_dir(w.sequence) if RENDERED else source_input(w.sequence),
    output:
        directory(store_dir("{sequence}")),
    params:
        dataset=stage_params("dataset"),
        spec=lambda w: SPECS[w.sequence],
        classes=lambda w: class_set_for(w.sequence),
        rendered=RENDERED,
    log:
        log_file("ingest", "{sequence}"),
    benchmark:
        bench_file("ingest", "{sequence}")
    resources:
        mem_mb=2000,
        runtime=60,
    script:
        "../scripts/ingest.py"


rule split:
    input:
        store=lambda w: store_dir(w.sequence),
        keyframes=lambda w: keyframe_record(w.sequence),
    output:
        split_file("{sequence}", "{ratio}"),
    params:
        seed=CFG["split"]["seed"],  # not split.ratio: the ratio is the wildcard, so one ratio's edit reruns only it
    log:
        log_file("split", "{sequence}-{ratio}"),
    benchmark:
        bench_file("split", "{sequence}-{ratio}")
    # a fraction of a second that every propagation, calibration and table waits for: first
    priority: 10
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/split.py"

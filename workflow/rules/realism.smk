# realism: sensor statistics of the synthetic sequences beside a real Kinect's
# (labelprop.realism.statistics; reference in config/realism/reference.yaml, docs/realism.md).


def clean_dataset():
    """The clean world: SyntheticSettings' defaults, only the experiment's image size kept."""
    render = CFG["dataset"]["render"]
    return {**CFG["dataset"], "name": "synthetic", "render": {k: render[k] for k in ("width", "height") if k in render}}


def clean_spec(sequence):
    """The sequence cut to realism.clean_frames frames, keyframes thinned so their spacing in
    frames stays the experiment's."""
    spec = dict(SPECS[sequence])
    frames = int(spec["frames"] or CFG["realism"]["clean_frames"])
    cut = max(2, min(frames, int(CFG["realism"]["clean_frames"])))
    keyframes = int(spec["keyframes"] or 2)
    if keyframes > 1 and frames > 1:
        keyframes = 1 + round((keyframes - 1) * (cut - 1) / (frames - 1))
    return {**spec, "frames": cut, "keyframes": max(2, min(cut, keyframes))}


rule render_clean:
    output:
        directory(clean_dir("{sequence}")),
    params:
        dataset=lambda w: clean_dataset(),
        spec=lambda w: clean_spec(w.sequence),
        classes=lambda w: class_set_for(w.sequence),
        annotated=True,
    log:
        log_file("realism", "clean-{sequence}"),
    benchmark:
        bench_file("realism", "clean-{sequence}")
    resources:
        mem_mb=2000,
        runtime=30,
    script:
        "../scripts/render.py"


rule realism_table:
    input:
        stores=[store_dir(s) for s in REALISM_SEQUENCES],
        clean=[clean_dir(s) for s in REALISM_SEQUENCES],
    output:
        **realism_files(),
    params:
        realism=stage_params("realism"),
        sequences=REALISM_SEQUENCES,
    log:
        log_file("realism", "table"),
    benchmark:
        bench_file("realism", "table")
    resources:
        mem_mb=2000,
        runtime=20,
    script:
        "../scripts/realism_table.py"

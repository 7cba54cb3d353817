# segmentation: temporally consistent segments (paper 2, section 3) against StreamGBH, Table 1.

from labelprop.evaluation.mapping_table1 import METHODS as SEGMENTATION_METHODS  # Table 1's rows


rule segmentation_consistent:
    input:
        store=lambda w: mapping_store_dir(w.sequence),
        poses=lambda w: mapping_poses_file(w.sequence),
    output:
        # the controls come from the same per-frame segments; the mapping ablation reads them
        consistent=segments_file("{sequence}", "consistent"),
        consistent_nocarry=segments_file("{sequence}", "consistent_nocarry"),
        independent=segments_file("{sequence}", "independent"),
    params:
        segmentation=stage_params("segmentation"),
    log:
        log_file("segmentation", "{sequence}-consistent"),
    benchmark:
        bench_file("segmentation", "{sequence}-consistent")
    resources:
        mem_mb=3000,
        runtime=30,
    script:
        "../scripts/segmentation_consistent.py"


rule segmentation_streamgbh:
    input:
        store=lambda w: mapping_store_dir(w.sequence),
        consistent=lambda w: segments_file(w.sequence, "consistent"),
    output:
        segments=segments_file("{sequence}", "streamgbh"),
        segments_total=segments_file("{sequence}", "streamgbh_total"),  # level matched on total supervoxels
        summary=segments_file("{sequence}", "streamgbh", "json"),
    params:
        segmentation=stage_params("segmentation"),
    log:
        log_file("segmentation", "{sequence}-streamgbh"),
    benchmark:
        bench_file("segmentation", "{sequence}-streamgbh")
    resources:
        mem_mb=4000,
        runtime=30,
    script:
        "../scripts/segmentation_streamgbh.py"


rule segmentation_metrics:
    input:
        store=lambda w: mapping_store_dir(w.sequence),
        poses=lambda w: mapping_poses_file(w.sequence),  # the switch fraction follows 3D points between frames
        **{m: (lambda w, m=m: segments_file(w.sequence, m)) for m in SEGMENTATION_METHODS},
    output:
        segmentation_metrics_file(),
    params:
        segmentation=stage_params("segmentation"),
    log:
        log_file("segmentation", "{sequence}-metrics"),
    benchmark:
        bench_file("segmentation", "{sequence}-metrics")
    resources:
        mem_mb=4000,
        runtime=15,
    script:
        "../scripts/segmentation_metrics.py"


rule segmentation_figure:
    input:
        store=lambda w: mapping_store_dir(w.sequence),
        consistent=lambda w: segments_file(w.sequence, "consistent"),
        streamgbh=lambda w: segments_file(w.sequence, "streamgbh"),
    output:
        report(segmentation_figure_file(), caption="../report/figure_segmentation.rst",
               category="Paper 2: semantic mapping", subcategory="Segmentation (Table 1)"),
    params:
        segmentation=stage_params("segmentation"),
    log:
        log_file("segmentation", "figure-{sequence}"),
    benchmark:
        bench_file("segmentation", "figure-{sequence}")
    resources:
        mem_mb=2000,
        runtime=5,
    script:
        "../scripts/segmentation_figure.py"


rule segmentation_levels:
    input:
        store=lambda w: mapping_store_dir(w.sequence),
        poses=lambda w: mapping_poses_file(w.sequence),
    output:
        segmentation_levels_file(),
    params:
        segmentation=stage_params("segmentation"),
    log:
        log_file("segmentation", "{sequence}-levels"),
    benchmark:
        bench_file("segmentation", "{sequence}-levels")
    resources:
        mem_mb=4000,
        runtime=30,
    script:
        "../scripts/segmentation_levels.py"


rule segmentation_level_curve:
    input:
        levels=[segmentation_levels_file(s) for s in MAP_SEQUENCES],
        metrics=[segmentation_metrics_file(s) for s in MAP_SEQUENCES],
    output:
        **level_curve_files(),
    params:
        specs=[MAP_SPECS[s] for s in MAP_SEQUENCES],
    log:
        log_file("segmentation", "level_curve"),
    benchmark:
        bench_file("segmentation", "level_curve")
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/segmentation_level_curve.py"


# the curve scores every StreamGBH level: about a minute per scene, so only when asked for

# poses: camera-to-world trajectory per sequence, under poses/<method>.txt; poses_file(seq) in
# common.smk picks the one later stages read (poses.method: gt | odometry | rgbd_odometry).
# tables/poses.* compares poses.table_methods against ground truth on every experiment sequence.
# poses_estimate reads the whole odometry group and nothing of poses, so choosing poses.method or
# the table re-estimates nothing.


rule poses_gt:
    input:
        store=lambda w: frames_dir(w.sequence),  # frames only: no label is read
    output:
        poses_file("{sequence}", "gt"),
    log:
        log_file("poses", "{sequence}-gt"),
    benchmark:
        bench_file("poses", "{sequence}-gt")
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/poses_gt.py"


rule poses_estimate:
    input:
        store=lambda w: frames_dir(w.sequence),  # frames only: no label is read
    output:
        poses=poses_file("{sequence}", "{method}"),
        status=poses_file("{sequence}", "{method}", "json"),
    wildcard_constraints:
        method="odometry|rgbd_odometry",
    params:
        odometry=stage_params("odometry"),
    log:
        log_file("poses", "{sequence}-{method}"),
    benchmark:
        bench_file("poses", "{sequence}-{method}")
    threads: 1
    resources:
        mem_mb=1500,
        runtime=30,
    script:
        "../scripts/poses_estimate.py"


rule poses_error:
    input:
        store=lambda w: store_dir(w.sequence),
        poses=[poses_file("{sequence}", m) for m in POSES_TABLE_METHODS],
        status=[poses_file("{sequence}", m, "json") for m in POSES_TABLE_METHODS],
    output:
        error=poses_error_file(),
        figure=report(trajectory_figure_file(), caption="../report/figure_trajectory.rst",
                      category="Both papers: camera poses", subcategory="Trajectory error"),
    params:
        methods=POSES_TABLE_METHODS,
        delta=CFG["poses"]["rpe_delta_frames"],
    log:
        log_file("poses", "{sequence}-error"),
    benchmark:
        bench_file("poses", "{sequence}-error")
    resources:
        mem_mb=800,
        runtime=5,
    script:
        "../scripts/poses_error.py"


rule poses_table:
    input:
        [poses_error_file(s) for s in SEQUENCES],
    output:
        poses_table_files(),
    params:
        sequences=SEQUENCES,
    log:
        log_file("poses", "table"),
    benchmark:
        bench_file("poses", "table")
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/poses_table.py"

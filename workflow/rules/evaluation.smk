# evaluation: the metric tables of both papers.

from labelprop.studies.sweeps import grid_variants


rule propagation_table1:
    input:
        stores=[store_dir(s) for s in PROP_SEQUENCES],
        splits=[split_file(s) for s in PROP_SEQUENCES],
    output:
        table1_files(),
    params:
        specs=[PROP_SPECS[s] for s in PROP_SEQUENCES],
        split=stage_params("split"),
    log:
        log_file("evaluation", "propagation_table1"),
    benchmark:
        bench_file("evaluation", "propagation_table1")
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/propagation_table1.py"


# Table II's notes state the error of the poses it propagated from where the poses table measures it.
MEASURED_POSES = bool(CFG["poses"]["table"]) and CFG["poses"]["method"] in POSES_TABLE_METHODS


rule propagation_table2:
    input:
        stores=[store_dir(s) for s in PROP_SEQUENCES],
        splits=[split_file(s) for s in PROP_SEQUENCES],
        runs=lambda w: table2_inputs(TABLE2_ROWS.items()),
        # the error of the trajectory propagated from, where the poses table measures it
        pose_errors=[poses_error_file(s) for s in PROP_SEQUENCES] if MEASURED_POSES else [],
    output:
        table2_files()["table"],
        differences=table2_files()["differences"],
        errors=table2_files()["errors"],
        reading=table2_files()["reading"],
    params:
        runs=lambda w: table2_params(TABLE2_ROWS.items()),
        sequences=PROP_SEQUENCES,
        classes=CFG["classes"]["propagation"],
        score_every=stage_params("propagation")["score_every"],
        interval_block=stage_params("propagation")["interval_block"],
        poses=CFG["poses"]["method"],
        title="Table II: label propagation accuracy (%) per sequence (paper 1)",
    log:
        log_file("evaluation", "propagation_table2"),
    benchmark:
        bench_file("evaluation", "propagation_table2")
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/propagation_table2.py"


# Leaving the pixels without keyframe evidence unlabelled: coverage, and how often the filled ones
# are wrong against the kept ones (labelprop.evaluation.coverage), on the runs Table II reads.
rule propagation_coverage:
    input:
        stores=[store_dir(s) for s in PROP_SEQUENCES],
        splits=[split_file(s) for s in PROP_SEQUENCES],
        runs=lambda w: table2_inputs(TABLE2_ROWS.items()),
    output:
        coverage_files(),
    params:
        runs=lambda w: table2_params(TABLE2_ROWS.items()),
        sequences=PROP_SEQUENCES,
        score_every=stage_params("propagation")["score_every"],
    log:
        log_file("evaluation", "propagation_coverage"),
    benchmark:
        bench_file("evaluation", "propagation_coverage")
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/propagation_coverage.py"


def sweep_grid_runs():
    """(OURS, variant) of ours' default run over experiment.sweeps.grid (labelprop.studies.sweeps)."""
    return [(OURS, v) for v in grid_variants(TABLE2_RUNS[OURS], EXPERIMENT["sweeps"]["grid"])]


# Not in `all`: snakemake -j2 propagation_sweep  (superpixel methods x occlusion modes x potts)
rule propagation_sweep:
    input:
        stores=[store_dir(s) for s in PROP_SEQUENCES],
        splits=[split_file(s) for s in PROP_SEQUENCES],
        runs=table2_inputs(sweep_grid_runs()),
    output:
        propagation_sweep_files(),
    params:
        runs=table2_params(sweep_grid_runs()),
        sequences=PROP_SEQUENCES,
        classes=CFG["classes"]["propagation"],
        score_every=stage_params("propagation")["frame_every"],
        interval_block=stage_params("propagation")["interval_block"],
        title=f"Propagation sweep of ours ({OURS}): superpixels x occlusion handling x Potts weight (%)",
    log:
        log_file("evaluation", "propagation_sweep"),
    benchmark:
        bench_file("evaluation", "propagation_sweep")
    resources:
        mem_mb=1000,
        runtime=20,
    script:
        "../scripts/propagation_table2.py"

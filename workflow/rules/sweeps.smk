# sweeps: experiment.sweeps.<parameter> lists expand into one propagation variant per value and
# Table II method (labelprop.studies.sweeps), each cached under propagated/<method>/<variant>/ and
# evaluated on its own keyframe split; tables/sweep_<parameter>.* and figures/sweeps/<parameter>.png.

from labelprop.studies.sweeps import PARAMETERS, default_values, sweep_runs

wildcard_constraints:
    parameter="|".join(PARAMETERS),


def sweep_points(parameter):
    return sweep_runs(TABLE2_RUNS, parameter, SWEEPS[parameter], SWEEPS["methods"], CFG["split"]["ratio"])


def sweep_jobs(parameter):
    """One evaluation job per (point, sequence): {method, variant, value, sequence}."""
    return [{**point, "sequence": s} for point in sweep_points(parameter) for s in PROP_SEQUENCES]


rule sweep_table:
    input:
        stores=[store_dir(s) for s in PROP_SEQUENCES],
        runs=lambda w: [propagated_dir(j["sequence"], j["method"], j["variant"]) for j in sweep_jobs(w.parameter)],
        splits=lambda w: [variant_split_file(j["sequence"], j["variant"]) for j in sweep_jobs(w.parameter)],
    output:
        csv=sweep_files()["csv"],
        md=sweep_files()["md"],
    params:
        runs=lambda w: sweep_jobs(w.parameter),
        sequences=PROP_SEQUENCES,
        classes=CFG["classes"]["propagation"],
        frame_every=stage_params("propagation")["frame_every"],
        label=lambda w: PARAMETERS[w.parameter],
        default=lambda w: default_values(CFG, w.parameter, [r["method"] for r in sweep_jobs(w.parameter)]),
    log:
        log_file("sweeps", "table-{parameter}"),
    benchmark:
        bench_file("sweeps", "table-{parameter}")
    resources:
        mem_mb=1000,
        runtime=20,
    script:
        "../scripts/sweep_table.py"


rule sweep_figure:
    input:
        sweep_files()["csv"],
    output:
        report(sweep_files()["figure"], caption="../report/sweep_figure.rst",
               category="Paper 1: label propagation", subcategory="Parameter sweeps"),
    params:
        label=lambda w: PARAMETERS[w.parameter],
    log:
        log_file("sweeps", "figure-{parameter}"),
    benchmark:
        bench_file("sweeps", "figure-{parameter}")
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/sweep_figure.py"

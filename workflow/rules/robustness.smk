# robustness: Table II accuracy against pose noise, depth-to-colour misregistration and keyframe
# spacing (labelprop.studies.robustness, docs/robustness.md). experiment.robustness lists expand into one
# propagation variant per value and method, each cached under propagated/<method>/<variant>/
# (the zero point is the default variant); tables/robustness.{csv,md}, figures/robustness.png.

from labelprop.studies.robustness import unique_runs

ROBUSTNESS = EXPERIMENT["robustness"]
# every distinct run once per sequence: the axes share their zero point and optical flow's reference
ROBUSTNESS_RUNS = [{**run, "sequence": s} for run in unique_runs(ROBUSTNESS_POINTS) for s in PROP_SEQUENCES]
# the keyframe axis' x value: each ratio's split, per sequence
ROBUSTNESS_SPACING = [{"setting": r, "sequence": s} for r in ROBUSTNESS["split_ratio"] for s in PROP_SEQUENCES]


rule robustness_table:
    input:
        stores=[store_dir(s) for s in PROP_SEQUENCES],
        runs=[propagated_dir(r["sequence"], r["method"], r["variant"]) for r in ROBUSTNESS_RUNS],
        splits=[variant_split_file(r["sequence"], r["variant"]) for r in ROBUSTNESS_RUNS],
        spacing_splits=[split_file(j["sequence"], j["setting"]) for j in ROBUSTNESS_SPACING],
    output:
        csv=robustness_files()["csv"],
        md=robustness_files()["md"],
    params:
        runs=ROBUSTNESS_RUNS,
        points=ROBUSTNESS_POINTS,
        spacing=ROBUSTNESS_SPACING,
        sequences=PROP_SEQUENCES,
        classes=CFG["classes"]["propagation"],
        score_every=stage_params("propagation")["score_every"],
    log:
        log_file("robustness", "table"),
    benchmark:
        bench_file("robustness", "table")
    resources:
        mem_mb=1000,
        runtime=20,
    script:
        "../scripts/robustness_table.py"


rule robustness_figure:
    input:
        robustness_files()["csv"],
    output:
        report(robustness_files()["figure"], caption="../report/figure_robustness.rst",
               category="Paper 1: label propagation", subcategory="Robustness curves"),
    log:
        log_file("robustness", "figure"),
    benchmark:
        bench_file("robustness", "figure")
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/robustness_figure.py"

# annotation budget: accuracy of the labelled video against the number of annotated keyframes,
# uniform spacing against `labelprop suggest` (labelprop.studies.annotation_budget), on synthetic data.
#   snakemake -j2 annotation_budget --config 'overrides=["experiment=annotation_budget"]'
# In `all` only under experiment=annotation_budget (its own results folder,
# results_annotation_budget/).

from labelprop.propagation.config_groups import method_groups
from labelprop.propagation.variant import parse_variant

BUDGET_STRATEGIES = ("uniform", "suggested")  # the ways to choose keyframes
BUDGET_KEYFRAMES = (1, 2, 3, 4, 5, 6, 8)  # annotated keyframes per sequence (the paper experiment has 4)

wildcard_constraints:
    strategy="|".join(BUDGET_STRATEGIES),


def budget_keyframes(sequence):
    """The budgets a sequence can take: fewer keyframes than it has frames."""
    frames = PROP_SPECS[sequence].get("frames")
    return [n for n in BUDGET_KEYFRAMES if frames is None or n < frames]


rule annotation_budget_points:
    input:
        store=lambda w: store_dir(w.sequence),
        poses=lambda w: poses_file(w.sequence),
        superpixels=lambda w: superpixels_dir(w.sequence),
    output:
        budget_points_file("{sequence}", "{strategy}"),
    params:
        budgets=lambda w: budget_keyframes(w.sequence),
        method=OURS,
        groups=method_groups(CFG, OURS, parse_variant(TABLE2_RUNS[OURS])),
        annotation=CFG["dataset"]["annotation"],
        every=stage_params("propagation")["score_every"],
        classes=lambda w: class_set_for(w.sequence),
    log:
        log_file("annotation_budget", "{sequence}-{strategy}"),
    benchmark:
        bench_file("annotation_budget", "{sequence}-{strategy}")
    resources:
        mem_mb=3000,
        runtime=60,
    script:
        "../scripts/annotation_budget_points.py"


rule annotation_budget:
    input:
        points=[budget_points_file(s, k) for s in PROP_SEQUENCES for k in BUDGET_STRATEGIES],
    output:
        table=budget_files()["table"],
        figure=report(budget_files()["figure"], caption="../report/annotation_budget.rst",
                      category="Paper 1: label propagation", subcategory="Annotation budget"),
    params:
        runs=[{"sequence": s, "strategy": k} for s in PROP_SEQUENCES for k in BUDGET_STRATEGIES],
        classes=CFG["classes"]["propagation"],
        every=stage_params("propagation")["score_every"],
    log:
        log_file("annotation_budget", "table"),
    benchmark:
        bench_file("annotation_budget", "table")
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/annotation_budget_table.py"

# segnet: paper 1's SegNet experiment (Sec. IV-B, Table III): five training sets over the
# training sequences, one model per set, seed and training length, scored on every annotated
# keyframe of the test sequences. Table III compares the sets under paper 1's schedule and, when
# segnet.schedule.equal_iterations is set, under one equal budget. Each job rule passes the
# segnet sub-groups it reads, whole (labelprop.config.segnet); Table III's rule, whose notes
# describe the whole experiment, takes the whole group.

import re as _re

from labelprop.config.segnet import ScheduleConfig
from labelprop.config.structured import structured
from labelprop.nets.train_predict import planned_runs, unique_models

SEGNET = stage_params("segnet")
SEGNET_TRAIN = [s for s in PROP_SEQUENCES if PROP_SPECS[s]["role"] == "train"]
SEGNET_TEST = [s for s in PROP_SEQUENCES if PROP_SPECS[s]["role"] == "test"]
SEGNET_SCHEDULE = structured(ScheduleConfig, SEGNET["schedule"], "segnet.schedule")
TRAINSET_NAMES = list(SEGNET_SCHEDULE.trainsets)
SEGNET_SEEDS = list(dict.fromkeys(int(s) for s in SEGNET_SCHEDULE.seeds))
SEGNET_RUNS = planned_runs(SEGNET_SCHEDULE)  # Table III's cells: schedule, set, iterations, seed
SEGNET_MODELS = unique_models(SEGNET_RUNS)  # (set, iterations, seed), each trained once
# A model's seed and iterations are in its path and training reads the network, training and
# compute groups, so editing the schedule, the sets, the evaluation or the figure retrains no
# model already trained.


def segnet_propagated_dir(sequence):
    """The projection-propagation output (the default variant, as Table II uses) whose labels
    the Prop training sets read; path helpers of common.smk / propagation.smk."""
    return propagated_dir(sequence, "projection", default_projection_variant())


# Fig. 6's models: GT, GT+Prop-small and GT+Prop-large under the paper's schedule, first seed
SEGNET_FIGURE_MODELS = [(r["trainset"], r["iterations"], r["seed"]) for r in SEGNET_RUNS
                        if r["schedule"] == "paper" and r["seed"] == SEGNET_SEEDS[0] and r["trainset"] in ("gt", "gt+prop-small", "gt+prop-large")]
SEGNET_FIGURE = figure_file("segnet_fig6")


wildcard_constraints:
    trainset="|".join(_re.escape(t) for t in TRAINSET_NAMES) or "none",
    iterations=r"\d+",
    seed=r"\d+",


rule segnet_trainsets:
    input:
        stores=[store_dir(s) for s in SEGNET_TRAIN],
        splits=[split_file(s) for s in SEGNET_TRAIN],
        propagated=[segnet_propagated_dir(s) for s in SEGNET_TRAIN],
    output:
        segnet_trainsets_file(),
    params:
        sets=SEGNET["sets"],
    log:
        log_file("segnet", "trainsets"),
    benchmark:
        bench_file("segnet", "trainsets")
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/segnet_splits.py"


rule segnet_train:
    input:
        trainsets=segnet_trainsets_file(),
    output:
        model=segnet_run_dir("{trainset}", "{iterations}", "{seed}") + "/model.pt",
        losses=segnet_run_dir("{trainset}", "{iterations}", "{seed}") + "/losses.csv",
    params:
        network=SEGNET["network"],
        training=SEGNET["training"],
        compute=SEGNET["compute"],
        classes=CFG["classes"]["propagation"],
        # not an output: Snakemake would delete it before a rerun, and resuming needs it
        checkpoints=lambda w: segnet_checkpoint_dir(w.trainset, w.iterations, w.seed),
    threads: SEGNET["compute"]["num_threads"]
    log:
        log_file("segnet", "train-{trainset}-it{iterations}-seed{seed}"),
    benchmark:
        bench_file("segnet", "train-{trainset}-it{iterations}-seed{seed}")
    resources:
        gpu=1,
        mem_mb=SEGNET["resources"]["train_mem_mb"],
        runtime=SEGNET["resources"]["train_runtime_min"],
    script:
        "../scripts/segnet_train.py"


rule segnet_evaluate:
    input:
        model=segnet_run_dir("{trainset}", "{iterations}", "{seed}") + "/model.pt",
        stores=[store_dir(s) for s in SEGNET_TEST],
    output:
        predictions=directory(segnet_run_dir("{trainset}", "{iterations}", "{seed}") + "/predictions"),
        scores=segnet_run_dir("{trainset}", "{iterations}", "{seed}") + "/scores.json",
    params:
        evaluation=SEGNET["evaluation"],
        compute=SEGNET["compute"],
        classes=CFG["classes"]["propagation"],
    threads: SEGNET["compute"]["num_threads"]
    log:
        log_file("segnet", "evaluate-{trainset}-it{iterations}-seed{seed}"),
    benchmark:
        bench_file("segnet", "evaluate-{trainset}-it{iterations}-seed{seed}")
    resources:
        gpu=1,
        mem_mb=2000,
        runtime=30,
    script:
        "../scripts/segnet_evaluate.py"


rule propagation_table3:
    input:
        trainsets=segnet_trainsets_file(),
        scores=[f"{segnet_run_dir(*model)}/scores.json" for model in SEGNET_MODELS],
        test_stores=[store_dir(s) for s in SEGNET_TEST],  # the ceiling row reads their annotations
    output:
        *table_files("propagation_table3"),
        runs=table_file("propagation_table3_runs", "csv"),
        tests=table_file("propagation_table3_tests", "csv"),
        reading=table_file("propagation_table3_reading", "md"),
    params:
        segnet=SEGNET,
        runs=SEGNET_RUNS,
        models=SEGNET_MODELS,
        test_sequences=SEGNET_TEST,
        classes=CFG["classes"]["propagation"],
    log:
        log_file("segnet", "propagation_table3"),
    benchmark:
        bench_file("segnet", "propagation_table3")
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/propagation_table3.py"


rule figure_segnet:
    input:
        stores=[store_dir(s) for s in SEGNET_TEST],
        # the first seed's models
        predictions=[f"{segnet_run_dir(*model)}/predictions" for model in SEGNET_FIGURE_MODELS],
    output:
        report(SEGNET_FIGURE, caption="../report/figure_segnet.rst", category="Paper 1: label propagation", subcategory="SegNet (Table III)"),
    params:
        figure_frames=SEGNET["figure_frames"],
        classes=CFG["classes"]["propagation"],
        models=[model[0] for model in SEGNET_FIGURE_MODELS],
    log:
        log_file("segnet", "figure"),
    benchmark:
        bench_file("segnet", "figure")
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/segnet_figure.py"

# segnet: paper 1's SegNet experiment (Sec. IV-B, Table III): five training sets over the
# training sequences, one model per set, seed and training length, scored on every annotated
# keyframe of the test sequences. Table III compares the sets under paper 1's schedule and, when
# segnet.schedule.equal_iterations is set, under one equal budget. Each job rule passes the
# segnet sub-groups it reads, whole (labelprop.config.segnet); Table III's rule, whose notes
# describe the whole experiment, takes the whole group.

import re as _re

from labelprop.nets.planned import unique_models

SEGNET_MODELS = unique_models(SEGNET_RUNS)  # (set, iterations, seed), each trained once
# Fig. 6's models: GT, GT+Prop-small and GT+Prop-large under the first schedule (paper 1's, or
# the converged one), first seed
SEGNET_FIGURE_MODELS = [
    (r["trainset"], r["iterations"], r["seed"])
    for r in SEGNET_RUNS
    if r["schedule"] == SEGNET_RUNS[0]["schedule"] and r["seed"] == SEGNET_SEEDS[0] and r["trainset"] in ("gt", "gt+prop-small", "gt+prop-large")
]


wildcard_constraints:
    trainset="|".join(_re.escape(t) for t in TRAINSET_NAMES) or "none",
    iterations=r"\d+",
    seed=r"\d+",


rule segnet_trainsets:
    input:
        stores=[store_dir(s) for s in SEGNET_TRAIN],
        splits=[split_file(s) for s in SEGNET_TRAIN],
        propagated=[ours_dir(s) for s in SEGNET_TRAIN],  # the Prop sets train on ours
    output:
        segnet_trainsets_file(),
    params:
        sets=stage_params("segnet")["sets"],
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
        # trained to convergence (segnet.stopping), their annotated frames decide where it stops
        validation=[store_dir(s) for s in SEGNET_VALIDATION] if SEGNET_STOPPING.validate_every else [],
    output:
        model=segnet_run_files()["model"],
        losses=segnet_run_files()["losses"],
    params:
        network=stage_params("segnet")["network"],
        training=stage_params("segnet")["training"],
        compute=stage_params("segnet")["compute"],
        stopping=stage_params("segnet")["stopping"],
        classes=CFG["classes"]["propagation"],
        # not an output: Snakemake would delete it before a rerun, and resuming needs it
        checkpoints=lambda w: segnet_checkpoint_dir(w.trainset, w.iterations, w.seed),
    threads: stage_params("segnet")["compute"]["num_threads"]
    log:
        log_file("segnet", "train-{trainset}-it{iterations}-seed{seed}"),
    benchmark:
        bench_file("segnet", "train-{trainset}-it{iterations}-seed{seed}")
    resources:
        gpu=1,
        mem_mb=stage_params("segnet")["resources"]["train_mem_mb"],
        runtime=stage_params("segnet")["resources"]["train_runtime_min"],
    script:
        "../scripts/segnet_train.py"


rule segnet_evaluate:
    input:
        model=segnet_run_files()["model"],
        stores=[store_dir(s) for s in SEGNET_TEST],
    output:
        predictions=directory(segnet_run_files()["predictions"]),
        scores=segnet_run_files()["scores"],
    params:
        evaluation=stage_params("segnet")["evaluation"],
        compute=stage_params("segnet")["compute"],
        classes=CFG["classes"]["propagation"],
    threads: stage_params("segnet")["compute"]["num_threads"]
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
        scores=[segnet_run_files(*model)["scores"] for model in SEGNET_MODELS],
        losses=[segnet_run_files(*model)["losses"] for model in SEGNET_MODELS],  # where a converged model stopped
        test_stores=[store_dir(s) for s in SEGNET_TEST],  # the ceiling row reads their annotations
    output:
        *table3_files()["table"],
        runs=table3_files()["runs"],
        tests=table3_files()["tests"],
        reading=table3_files()["reading"],
    params:
        segnet=stage_params("segnet"),
        runs=SEGNET_RUNS,
        models=SEGNET_MODELS,
        converged=bool(SEGNET_STOPPING.validate_every),
        test_sequences=SEGNET_TEST,
        validation_sequences=SEGNET_VALIDATION,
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
        predictions=[segnet_run_files(*model)["predictions"] for model in SEGNET_FIGURE_MODELS],
    output:
        report(segnet_figure_file(), caption="../report/figure_segnet.rst", category="Paper 1: label propagation", subcategory="SegNet (Table III)"),
    params:
        figure_frames=stage_params("segnet")["figure_frames"],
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

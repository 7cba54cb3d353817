# segnet: paper 1's SegNet experiment (Sec. IV-B, Table III): five training sets over the
# training sequences, one model each, scored on every annotated keyframe of the test sequences.

import re as _re

SEGNET = stage_params("segnet")
SEGNET_TRAIN = [s for s in PROP_SEQUENCES if PROP_SPECS[s]["role"] == "train"]
SEGNET_TEST = [s for s in PROP_SEQUENCES if PROP_SPECS[s]["role"] == "test"]
TRAINSET_NAMES = list(SEGNET["trainsets"])
SEGNET_SEEDS = list(dict.fromkeys(int(s) for s in SEGNET["seeds"]))
# what training depends on: editing the figure, evaluation or set-construction keys, or adding
# a seed, retrains nothing already trained (each job gets its own seed)
SEGNET_TRAINING = {k: v for k, v in SEGNET.items() if k not in ("figure_frames", "eval_batch_size", "prop_small_seed", "prop_large_every", "trainsets", "seeds", "train_mem_mb", "train_runtime_min")}
SEGNET_SETS = {k: SEGNET[k] for k in ("prop_small_seed", "prop_large_every")}  # what rule splits reads (it writes all five sets)
SEGNET_EVALUATION = {k: SEGNET[k] for k in ("device", "eval_batch_size", "num_threads")}  # and segnet_evaluate


def segnet_propagated_dir(sequence):
    """The projection-propagation output (the default variant, as Table II uses) whose labels
    the Prop training sets read; path helpers of common.smk / propagation.smk."""
    return propagated_dir(sequence, "projection", default_projection_variant())


def segnet_run_dir(trainset, seed):
    """One trained model: a training set and a seed."""
    return f"{RESULTS}/segnet/{trainset}/seed{seed}"


SEGNET_TRAINSETS_FILE = f"{RESULTS}/segnet/trainsets.json"
SEGNET_FIGURE = f"{RESULTS}/figures/segnet_fig6.png"


wildcard_constraints:
    trainset="|".join(_re.escape(t) for t in TRAINSET_NAMES) or "none",
    seed=r"\d+",


rule splits:
    input:
        stores=[store_dir(s) for s in SEGNET_TRAIN],
        splits=[split_file(s) for s in SEGNET_TRAIN],
        propagated=[segnet_propagated_dir(s) for s in SEGNET_TRAIN],
    output:
        SEGNET_TRAINSETS_FILE,
    params:
        segnet=SEGNET_SETS,
    log:
        log_file("segnet", "splits"),
    benchmark:
        bench_file("segnet", "splits")
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/segnet_splits.py"


rule segnet_train:
    input:
        trainsets=SEGNET_TRAINSETS_FILE,
    output:
        model=segnet_run_dir("{trainset}", "{seed}") + "/model.pt",
        losses=segnet_run_dir("{trainset}", "{seed}") + "/losses.csv",
    params:
        segnet=SEGNET_TRAINING,
        classes=CFG["classes"]["propagation"],
        # not an output: Snakemake would delete it before a rerun, and resuming needs it
        checkpoints=lambda w: f"{RESULTS}/segnet/checkpoints/{w.trainset}-seed{w.seed}",
    threads: SEGNET["num_threads"]
    log:
        log_file("segnet", "train-{trainset}-seed{seed}"),
    benchmark:
        bench_file("segnet", "train-{trainset}-seed{seed}")
    resources:
        gpu=1,
        mem_mb=SEGNET["train_mem_mb"],
        runtime=SEGNET["train_runtime_min"],
    script:
        "../scripts/segnet_train.py"


rule segnet_evaluate:
    input:
        model=segnet_run_dir("{trainset}", "{seed}") + "/model.pt",
        stores=[store_dir(s) for s in SEGNET_TEST],
    output:
        predictions=directory(segnet_run_dir("{trainset}", "{seed}") + "/predictions"),
        scores=segnet_run_dir("{trainset}", "{seed}") + "/scores.json",
    params:
        segnet=SEGNET_EVALUATION,
        classes=CFG["classes"]["propagation"],
    threads: SEGNET["num_threads"]
    log:
        log_file("segnet", "evaluate-{trainset}-seed{seed}"),
    benchmark:
        bench_file("segnet", "evaluate-{trainset}-seed{seed}")
    resources:
        gpu=1,
        mem_mb=2000,
        runtime=30,
    script:
        "../scripts/segnet_evaluate.py"


rule table3:
    input:
        trainsets=SEGNET_TRAINSETS_FILE,
        scores=[f"{segnet_run_dir(t, s)}/scores.json" for t in TRAINSET_NAMES for s in SEGNET_SEEDS],
    output:
        *table_files("propagation_table3"),
        runs=f"{RESULTS}/tables/propagation_table3_runs.csv",
    params:
        segnet=SEGNET,
        runs=[(t, s) for t in TRAINSET_NAMES for s in SEGNET_SEEDS],
        test_sequences=SEGNET_TEST,
    log:
        log_file("segnet", "table3"),
    benchmark:
        bench_file("segnet", "table3")
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/segnet_table3.py"


rule figure_segnet:
    input:
        stores=[store_dir(s) for s in SEGNET_TEST],
        # the first seed's models
        predictions=[f"{segnet_run_dir(t, SEGNET_SEEDS[0])}/predictions" for t in ("gt", "gt+prop-small", "gt+prop-large") if t in TRAINSET_NAMES],
    output:
        report(SEGNET_FIGURE, caption="../report/figure_segnet.rst", category="Paper 1: label propagation", subcategory="SegNet (Table III)"),
    params:
        figure_frames=SEGNET["figure_frames"],
        classes=CFG["classes"]["propagation"],
        models=[t for t in ("gt", "gt+prop-small", "gt+prop-large") if t in TRAINSET_NAMES],
    log:
        log_file("segnet", "figure"),
    benchmark:
        bench_file("segnet", "figure")
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/segnet_figure.py"


if SEGNET_TRAIN and SEGNET_TEST and TRAINSET_NAMES and SEGNET_SEEDS:
    ALL_TARGETS += table_files("propagation_table3") + [SEGNET_FIGURE]

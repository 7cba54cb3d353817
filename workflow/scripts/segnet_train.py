"""Rule segnet_train: train SegNet on one training set with one seed (resumes from its checkpoint);
trained to convergence, the validation sequences' annotated frames decide where it stops."""

import pandas as pd

from labelprop.io import FrameStore, atomic_write_text
from labelprop.io.artifacts import read_json
from labelprop.logs import log_to
from labelprop.nets.train_predict import train_on
from labelprop.nets.training import TrainRun
from labelprop.nets.trainsets import annotated_samples, trainset_from_json

with log_to(snakemake.log[0]) as log:
    trainset = snakemake.wildcards.trainset
    manifest = read_json(snakemake.input.trainsets, "training-set manifest", "segnet_trainsets")
    samples = trainset_from_json(manifest, trainset, snakemake.input.trainsets)
    params = snakemake.params
    groups = {
        "network": params.network,
        "training": params.training,
        "compute": params.compute,
        "stopping": params.stopping,
    }
    run = TrainRun.from_groups(groups, int(snakemake.wildcards.seed), num_threads=snakemake.threads)
    validation = [s for store in snakemake.input.validation for s in annotated_samples(FrameStore(store))]
    n_classes = len(snakemake.params.classes["classes"])
    iterations = int(snakemake.wildcards.iterations)
    result = train_on(
        samples,
        trainset,
        n_classes,
        run,
        iterations,
        snakemake.output.model,
        snakemake.params.checkpoints,
        validation_samples=validation,
    )
    losses = pd.DataFrame(result.losses, columns=["iteration", "loss"])
    if run.validates:  # the validation loss and IoU at each check, blank between checks
        checks = pd.DataFrame(
            [(done, measured["loss"], measured["iou"]) for done, measured in result.validation],
            columns=["iteration", "validation_loss", "validation_iou"],
        )
        losses = losses.merge(checks, on="iteration", how="left")
    atomic_write_text(snakemake.output.losses, losses.to_csv(index=False, float_format="%.6g"))
    log.info(
        "%s, %d iterations, seed %s: loss %.4f -> %.4f over %d iterations%s",
        trainset,
        iterations,
        snakemake.wildcards.seed,
        losses.loss.iloc[0],
        losses.loss.iloc[-1],
        len(losses),
        f", best validation {run.stopping.criterion} at {result.best_iteration}" if run.validates else "",
    )

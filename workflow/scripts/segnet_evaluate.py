"""Rule segnet_evaluate: predict every annotated keyframe of the test sequences and score them."""

import json

import numpy as np

from labelprop.classes import ClassSet
from labelprop.config.segnet import ComputeConfig, EvaluationConfig
from labelprop.config.structured import structured
from labelprop.io import FrameStore, atomic_write_text
from labelprop.logs import log_to
from labelprop.metrics import confusion_matrix, scores
from labelprop.nets.train_predict import predict_test_keyframes

with log_to(snakemake.log[0]) as log:
    classes = ClassSet.from_dict(snakemake.params.classes)
    evaluation = structured(EvaluationConfig, snakemake.params.evaluation, "segnet.evaluation")
    compute = structured(ComputeConfig, snakemake.params.compute, "segnet.compute")  # inference reads the device
    stores = [FrameStore(s) for s in snakemake.input.stores]
    pairs = predict_test_keyframes(
        snakemake.input.model, stores, snakemake.output.predictions, classes, evaluation, compute
    )
    confusion = sum(confusion_matrix(gt, pred, len(classes)) for gt, pred in pairs)
    result = scores(confusion)
    log.info(
        "%s: global %.3f, per-class %.3f, IoU %.3f on %d keyframes",
        snakemake.wildcards.trainset,
        result["global"],
        result["average_per_class"],
        result["mean_iou"],
        len(pairs),
    )
    out = {
        "trainset": snakemake.wildcards.trainset,
        "iterations": int(snakemake.wildcards.iterations),
        "seed": int(snakemake.wildcards.seed),
        "keyframes": len(pairs),
        "sequences": [s.name for s in stores],
        "global": result["global"],
        "per_class": result["average_per_class"],
        "iou": result["mean_iou"],
        "per_class_accuracy": {
            n: (None if np.isnan(v) else float(v)) for n, v in zip(classes.names, result["per_class_accuracy"])
        },
        "per_class_iou": {
            n: (None if np.isnan(v) else float(v)) for n, v in zip(classes.names, result["per_class_iou"])
        },
        "confusion": np.asarray(confusion).tolist(),
    }
    atomic_write_text(snakemake.output.scores, json.dumps(out, indent=1) + "\n")

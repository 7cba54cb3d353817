"""Paper 1's SegNet experiment, one step at a time: train a model on one training set, then
predict every annotated keyframe of the test sequences. Rules and notebooks call these."""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np
from tqdm import tqdm

from labelprop.classes import ClassSet
from labelprop.config.segnet import ComputeConfig, EvaluationConfig
from labelprop.io.atomic import atomic_directory
from labelprop.io.framestore import FrameStore
from labelprop.io.images import write_label
from labelprop.nets.class_weights import class_pixel_counts, median_frequency_weights
from labelprop.nets.data import LabelledImages, Sample
from labelprop.nets.device import select_device
from labelprop.nets.predict import predict_labels
from labelprop.nets.training import TrainResult, TrainRun, load_model, save_model, train_segnet

log = logging.getLogger("labelprop")


def class_weights(data: LabelledImages, balancing: str) -> np.ndarray:
    """Median-frequency weights of this training set (class 0 weight 0), or uniform."""
    pixels, image_pixels = class_pixel_counts(data.labels(), data.n_classes)
    if balancing == "median_frequency":
        return median_frequency_weights(pixels, image_pixels)
    if balancing == "none":
        return (pixels > 0).astype(np.float64)
    raise ValueError(f"segnet.training.class_balancing must be median_frequency or none, found {balancing!r}")


def train_on(
    samples: list[Sample],
    trainset: str,
    n_classes: int,
    run: TrainRun,
    iterations: int,
    model_path,
    checkpoint_dir=None,
    progress=True,
    validation_samples: list[Sample] | None = None,
) -> TrainResult:
    """Train on one training set for `iterations` (the cap, when `run` trains to convergence on
    `validation_samples`) and save the model (with its class weights) to `model_path`."""
    if not samples:
        raise ValueError(f"training set {trainset} is empty: check the training sequences and their propagated labels")
    size = (run.network.width, run.network.height)
    data = LabelledImages(samples, size, n_classes, cache=run.training.cache_images)
    validation = None
    if run.validates:
        if not validation_samples:
            raise ValueError(
                "segnet.stopping.validate_every is set but the validation sequences have no annotated frame"
            )
        validation = LabelledImages(validation_samples, size, n_classes, cache=True)
    weights = class_weights(data, run.training.class_balancing)
    log.info("%s: %d images, class weights %s", trainset, len(data), np.round(weights, 3).tolist())
    result = train_segnet(data, weights, run, iterations, checkpoint_dir, progress, validation=validation)
    save_model(model_path, result.model, run.network, weights, size)
    return result


def predict_test_keyframes(
    model_path,
    stores: list[FrameStore],
    out_dir,
    classes: ClassSet,
    evaluation: EvaluationConfig,
    compute: ComputeConfig,
    progress=True,
) -> list[tuple[np.ndarray, np.ndarray]]:
    """Predict every annotated keyframe of the test stores, write them as indexed PNGs under
    out_dir/<sequence>/<frame_id>.png, and return (annotation, prediction) pairs."""
    device = select_device(compute.device)
    model, meta = load_model(model_path, device)
    pairs = []
    with atomic_directory(out_dir) as tmp:
        for store in stores:
            frames = store.keyframes
            for start in tqdm(
                range(0, len(frames), evaluation.batch_size), desc=f"predict {store.name}", disable=not progress
            ):
                chunk = frames[start : start + evaluation.batch_size]
                predicted = predict_labels(
                    model, [store.color(f) for f in chunk], tuple(meta["size"]), device, len(chunk)
                )
                for frame_id, labels in zip(chunk, predicted):
                    write_label(Path(tmp) / store.name / f"{frame_id}.png", labels, classes.palette)
                    pairs.append((store.label(frame_id), labels))
    return pairs

"""SegNet on propagated labels (paper 1, Sec. IV-B): network, class weights, training sets,
training loop with checkpoints, inference."""

from labelprop.nets.class_weights import class_pixel_counts, median_frequency_weights
from labelprop.nets.data import LabelledImages, Sample
from labelprop.nets.predict import predict_labels
from labelprop.nets.segnet import SegNet, build_segnet
from labelprop.nets.training import TrainResult, load_model, save_model, train_segnet
from labelprop.nets.trainsets import TRAINSETS, TrainingSequence, build_training_sets, propagation_intervals

__all__ = [
    "LabelledImages",
    "Sample",
    "SegNet",
    "TRAINSETS",
    "TrainResult",
    "TrainingSequence",
    "build_segnet",
    "build_training_sets",
    "class_pixel_counts",
    "load_model",
    "median_frequency_weights",
    "predict_labels",
    "propagation_intervals",
    "save_model",
    "train_segnet",
]

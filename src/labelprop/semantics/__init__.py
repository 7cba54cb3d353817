"""Semantic scores of segments (paper 2, 3.4): features, probabilistic SVM, semantic transfer."""

from labelprop.semantics.classifier import SegmentClassifier, load_classifier, save_classifier, train_classifier
from labelprop.semantics.features import N_FEATURES, feature_names, segment_features, segment_majority
from labelprop.semantics.transfer import transfer_frame, transfer_sequence

__all__ = [
    "N_FEATURES",
    "SegmentClassifier",
    "feature_names",
    "load_classifier",
    "save_classifier",
    "segment_features",
    "segment_majority",
    "train_classifier",
    "transfer_frame",
    "transfer_sequence",
]

"""Probabilistic SVM over segment features (paper 2, 3.4): per-segment class probabilities.

scikit-learn's SVC behind a StandardScaler, its decision values Platt-scaled (sigmoid) into
probabilities by CalibratedClassifierCV on cross-validated predictions (ensemble=False: one SVM
on all the data, as SVC(probability=True) did before its deprecation); training segments are
subsampled to `max_train_segments` with the config seed so training stays a few seconds and two
runs give the same model.
"""

from __future__ import annotations

import pickle
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from sklearn.calibration import CalibratedClassifierCV
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.svm import SVC

from labelprop.config.mapping import MappingClassifierConfig
from labelprop.errors import InputError
from labelprop.io.atomic import atomic_path


@dataclass
class SegmentClassifier:
    """A fitted model and the label space: probability column k is class id k + 1 (0 = unknown
    is never predicted); classes absent from the training data get probability 0."""

    model: object
    n_labels: int  # classes 1..n_labels
    trained_classes: np.ndarray  # class ids seen in training, in the model's column order

    def predict_proba(self, features: np.ndarray) -> np.ndarray:
        """(S, F) features -> (S, n_labels) float32 probabilities, rows summing to 1."""
        out = np.zeros((len(features), self.n_labels), dtype=np.float32)
        if len(features) == 0:
            return out
        if len(self.trained_classes) == 1:
            out[:, self.trained_classes[0] - 1] = 1.0
            return out
        out[:, self.trained_classes - 1] = self.model.predict_proba(features)
        return out / out.sum(axis=1, keepdims=True)


def train_classifier(
    features: np.ndarray, labels: np.ndarray, n_labels: int, params: MappingClassifierConfig
) -> SegmentClassifier:
    """Fit on segments with a known class (labels 1..n_labels; 0 and negatives are skipped)."""
    keep = (labels >= 1) & (labels <= n_labels) & np.all(np.isfinite(features), axis=1)
    features, labels = features[keep], labels[keep]
    if len(labels) == 0:
        raise InputError(
            None, "no training segment has a known class: the training frames carry no labels of the class set"
        )
    rng = np.random.default_rng(params.seed)
    if len(labels) > params.max_train_segments:
        chosen = np.sort(rng.choice(len(labels), params.max_train_segments, replace=False))
        features, labels = features[chosen], labels[chosen]
    folds = int(params.calibration_folds)
    if folds >= 2:  # every class needs a member in each calibration fold: drop rarer ones
        common = np.bincount(labels)[labels] >= folds
        features, labels = features[common], labels[common]
    classes = np.unique(labels)
    if len(classes) == 0:
        raise InputError(
            None,
            f"no class has {folds} training segments: label more frames or lower mapping.classifier.calibration_folds",
        )
    if len(classes) == 1:
        return SegmentClassifier(None, n_labels, classes)
    svc = SVC(
        C=params.C,
        kernel=params.kernel,
        gamma=params.gamma,
        class_weight=params.class_weight,
        random_state=params.seed,
        cache_size=500,
    )
    model = make_pipeline(StandardScaler(), svc)
    if folds >= 2:
        model = CalibratedClassifierCV(model, method="sigmoid", cv=folds, ensemble=False)
    model.fit(features, labels)
    return SegmentClassifier(model, n_labels, model.classes_.astype(np.int64))


def save_classifier(path: str | Path, classifier: SegmentClassifier) -> None:
    with atomic_path(path) as tmp:
        tmp.write_bytes(pickle.dumps(classifier, protocol=pickle.HIGHEST_PROTOCOL))


def load_classifier(path: str | Path) -> SegmentClassifier:
    path = Path(path)
    if not path.is_file():
        raise InputError(path, "classifier file is missing: run the mapping_classifier rule first")
    try:
        classifier = pickle.loads(path.read_bytes())
    except Exception as exc:  # a truncated or foreign pickle
        raise InputError(path, f"unreadable classifier ({exc}); delete it and re-run mapping_classifier") from exc
    if not isinstance(classifier, SegmentClassifier):
        raise InputError(path, "not a labelprop segment classifier; delete it and re-run mapping_classifier")
    return classifier

"""Paper 1's metrics on hand-made confusion cases."""

import numpy as np
import pytest

from labelprop.metrics import confusion_matrix, scores


def test_confusion_ignores_unknown_ground_truth():
    gt = np.array([[0, 1, 1], [2, 2, 0]])
    pred = np.array([[2, 1, 0], [2, 1, 1]])
    cm = confusion_matrix(gt, pred, 3)
    assert cm.sum() == 4  # the two gt == 0 pixels are ignored
    assert cm[1, 1] == 1 and cm[1, 0] == 1 and cm[2, 2] == 1 and cm[2, 1] == 1


def test_scores_known_values():
    # class 1: 3 of 4 right, 1 predicted as 2; class 2: 1 of 2 right, 1 predicted as 1;
    # one more pixel of class 1 predicted 0
    cm = np.zeros((3, 3), int)
    cm[1, 1], cm[1, 2], cm[1, 0] = 3, 1, 1
    cm[2, 2], cm[2, 1] = 1, 1
    s = scores(cm)
    assert s["global"] == pytest.approx(4 / 7)
    assert s["per_class_accuracy"][1] == pytest.approx(3 / 5)
    assert s["per_class_accuracy"][2] == pytest.approx(1 / 2)
    assert s["average_per_class"] == pytest.approx((3 / 5 + 1 / 2) / 2)
    assert s["per_class_iou"][1] == pytest.approx(3 / (5 + 4 - 3))
    assert s["per_class_iou"][2] == pytest.approx(1 / (2 + 2 - 1))
    assert s["mean_iou"] == pytest.approx((3 / 6 + 1 / 3) / 2)
    assert np.isnan(s["per_class_accuracy"][0])


def test_absent_classes_do_not_enter_the_means():
    cm = np.zeros((4, 4), int)
    cm[1, 1] = 10
    cm[1, 3] = 10  # class 3 is predicted but never in the ground truth
    s = scores(cm)
    assert s["average_per_class"] == pytest.approx(0.5)
    assert s["mean_iou"] == pytest.approx(0.5)
    assert np.isnan(s["per_class_iou"][2]) and np.isnan(s["per_class_iou"][3])


def test_perfect_prediction_and_size_mismatch():
    gt = np.random.default_rng(0).integers(0, 5, (10, 12))
    s = scores(confusion_matrix(gt, gt, 5))
    assert s["global"] == s["average_per_class"] == s["mean_iou"] == 1.0
    with pytest.raises(ValueError):
        confusion_matrix(gt, gt[:, :5], 5)

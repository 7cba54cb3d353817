"""Paper 1's propagation metrics, from a confusion matrix accumulated over frames.

Pixels whose ground truth is class 0 (unknown/unlabelled) are ignored; a prediction of 0 on a
labelled pixel counts as wrong. With TP_c, FN_c, FP_c counted over the remaining pixels:
  per-class accuracy  TP_c / (TP_c + FN_c)            (proportion of class c labelled correctly)
  average per-class   mean of per-class accuracy over the classes present in the ground truth
  IoU                 TP_c / (TP_c + FP_c + FN_c), averaged over the same classes (mean IoU)
  global              sum_c TP_c / labelled pixels
"""

from __future__ import annotations

import numpy as np


def confusion_matrix(gt: np.ndarray, pred: np.ndarray, n_classes: int) -> np.ndarray:
    """(n, n) int64 counts, rows = ground truth, columns = prediction; gt == 0 ignored."""
    if gt.shape != pred.shape:
        raise ValueError(f"ground truth {gt.shape} and prediction {pred.shape} differ in size")
    keep = gt.ravel() > 0
    g = gt.ravel()[keep].astype(np.int64)
    p = pred.ravel()[keep].astype(np.int64)
    if g.size and (g.max() >= n_classes or p.max() >= n_classes):
        raise ValueError(f"class id {max(g.max(), p.max())} outside 0..{n_classes - 1}")
    return np.bincount(g * n_classes + p, minlength=n_classes * n_classes).reshape(n_classes, n_classes)


def scores(confusion: np.ndarray) -> dict:
    """Metrics (fractions in [0, 1]) of a confusion matrix; per-class values are NaN for absent classes."""
    confusion = np.asarray(confusion, dtype=np.float64)
    tp = np.diag(confusion)
    gt_count = confusion.sum(axis=1)
    pred_count = confusion.sum(axis=0)
    present = gt_count > 0
    present[0] = False
    with np.errstate(invalid="ignore", divide="ignore"):
        accuracy = np.where(present, tp / gt_count, np.nan)
        iou = np.where(present, tp / (gt_count + pred_count - tp), np.nan)
    total = gt_count[1:].sum()
    return {
        "global": float(tp[1:].sum() / total) if total else float("nan"),
        "average_per_class": float(np.nanmean(accuracy)) if present.any() else float("nan"),
        "mean_iou": float(np.nanmean(iou)) if present.any() else float("nan"),
        "per_class_accuracy": accuracy,
        "per_class_iou": iou,
        "pixels": int(total),
    }


def batch_scores(confusions: np.ndarray) -> dict[str, np.ndarray]:
    """global, average_per_class and mean_iou (fractions) of a stack (B, n, n) of confusion
    matrices at once, as `scores` computes them one by one (the bootstrap scores thousands)."""
    confusions = np.asarray(confusions, dtype=np.float64)
    tp = np.diagonal(confusions, axis1=1, axis2=2)
    gt_count = confusions.sum(axis=2)
    pred_count = confusions.sum(axis=1)
    present = gt_count > 0
    present[:, 0] = False
    with np.errstate(invalid="ignore", divide="ignore"):
        accuracy = np.where(present, tp / gt_count, np.nan)
        iou = np.where(present, tp / (gt_count + pred_count - tp), np.nan)
        total = gt_count[:, 1:].sum(axis=1)
        n_present = present.sum(axis=1)
        return {
            "global": np.where(total > 0, tp[:, 1:].sum(axis=1) / total, np.nan),
            "average_per_class": np.where(n_present > 0, np.nansum(accuracy, axis=1) / n_present, np.nan),
            "mean_iou": np.where(n_present > 0, np.nansum(iou, axis=1) / n_present, np.nan),
        }

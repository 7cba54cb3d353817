"""Paper 2, Table 2: the segment classifier's per-class precision TP / (TP + FP + FN) on the
test frames, with the per-pixel accuracy and the per-class average, beside paper 2's numbers."""

from __future__ import annotations

import numpy as np
import pandas as pd

from labelprop.paper_numbers import PAPER2_TABLE2, PAPER2_TABLE2_AVERAGES


def class_precision(confusion: np.ndarray) -> np.ndarray:
    """Equation 11 per class 1..C-1 of a (C, C) confusion (rows gt, columns prediction; class 0 =
    unknown is not a class). A class absent from both gt and prediction gives NaN."""
    c = np.asarray(confusion, dtype=np.float64)
    tp = np.diag(c)[1:]
    denominator = c[1:, :].sum(axis=1) + c[:, 1:].sum(axis=0) - tp
    return np.where(denominator > 0, tp / np.where(denominator > 0, denominator, 1), np.nan)


def pixel_accuracy(confusion: np.ndarray) -> float:
    """Correct pixels over pixels with a known ground-truth class (unknown predictions are wrong)."""
    c = np.asarray(confusion, dtype=np.float64)
    total = c[1:].sum()
    return float(np.trace(c[1:, 1:]) / total) if total else float("nan")


def table2(
    class_names: list[str], confusions: dict[str, np.ndarray], headline: np.ndarray | None = None
) -> pd.DataFrame:
    """class_names: the class set's names (0 = unknown first); confusions: scene -> (C, C);
    headline: the confusion of the `ours` column (NYU's test images under the nyu_labelled
    protocol), by default all scenes pooled. Rows: every class, then per-pixel and per-class;
    columns: ours, each scene, paper."""
    pooled = sum(confusions.values()) if headline is None else np.asarray(headline)
    columns = {"ours": pooled, **{f"ours_{scene}": c for scene, c in confusions.items()}}
    records = [{"class": name} for name in class_names[1:]] + [{"class": "per-pixel"}, {"class": "per-class"}]
    for column, conf in columns.items():
        precision = class_precision(conf) * 100
        values = [*precision, pixel_accuracy(conf) * 100, np.nanmean(precision)]
        for record, value in zip(records, values):
            record[column] = value
    paper = {
        **PAPER2_TABLE2,
        "per-pixel": PAPER2_TABLE2_AVERAGES["per_pixel"],
        "per-class": PAPER2_TABLE2_AVERAGES["per_class"],
    }
    for record in records:
        record["paper"] = paper.get(record["class"])
    return pd.DataFrame.from_records(records)

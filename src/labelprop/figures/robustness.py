"""Robustness figure: accuracy against each degradation, one panel per axis, one line per method.

Error bars are the table's 95 % t intervals over sequences. A method that reads neither
poses nor depth (optical flow) has one run on those axes: a flat line with its interval shaded,
so the projection curves can be read against the baseline they must beat.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from labelprop.figures.common import save_figure  # noqa: E402
from labelprop.studies.robustness import AXES, KEYFRAME_AXIS, METHODS  # noqa: E402

METRICS = {"global": "global accuracy (%)", "average_per_class": "average per class (%)", "mean_iou": "mean IoU (%)"}
X_LABELS = {KEYFRAME_AXIS: "mean seconds between propagation keyframes (s)"}


def robustness_figure(table: pd.DataFrame, path: str | Path, metric: str = "mean_iou") -> None:
    """One row of panels per protocol (keyframes, dense), one column per axis the table has."""
    axes_present = [a for a, _ in AXES.values() if a in set(table["axis"])]
    protocols = list(dict.fromkeys(table["protocol"]))
    figure, panels = plt.subplots(
        len(protocols), len(axes_present), figsize=(4.0 * len(axes_present), 3.3 * len(protocols)), squeeze=False
    )
    colours = {m: f"C{i}" for i, m in enumerate(METHODS)}
    for row, protocol in enumerate(protocols):
        for col, axis_name in enumerate(axes_present):
            panel = panels[row][col]
            part = table[(table["protocol"] == protocol) & (table["axis"] == axis_name)]
            for method, group in part.groupby("method", sort=False):
                _draw_method(panel, group, metric, method, colours.get(method))
            unit = part["unit"].iloc[0]
            panel.set_xlabel(X_LABELS.get(axis_name, f"{axis_name} ({unit})"))
            panel.set_ylabel(METRICS[metric])
            panel.set_title(f"{axis_name}, {protocol} protocol")
            panel.grid(alpha=0.3)
            panel.legend(fontsize=7)
    figure.tight_layout()
    save_figure(figure, path)


def _draw_method(panel, group: pd.DataFrame, metric: str, method: str, colour) -> None:
    if group["reference"].all():
        first = group.iloc[0]
        panel.axhline(first[metric], color=colour, linestyle="--", label=f"{method} (reads no poses or depth)")
        low, high = first[f"{metric}_ci_low"], first[f"{metric}_ci_high"]
        if np.isfinite(low) and np.isfinite(high):
            panel.axhspan(low, high, color=colour, alpha=0.12)
        return
    group = group.sort_values("value")
    y = group[metric].to_numpy()
    low, high = group[f"{metric}_ci_low"].to_numpy(), group[f"{metric}_ci_high"].to_numpy()
    error = np.nan_to_num(np.vstack([y - low, high - y]), nan=0.0)  # one sequence: no interval
    panel.errorbar(group["value"], y, yerr=error, marker="o", capsize=3, color=colour, label=method)

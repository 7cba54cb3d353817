"""Sweep plot: global accuracy and mean IoU against the swept parameter, one line per method."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

from labelprop.figures.common import save_figure  # noqa: E402

METRICS = {"global": "global accuracy (%)", "mean_iou": "mean IoU (%)"}


def sweep_figure(summary: pd.DataFrame, parameter: str, label: str, path: str | Path, log_x: bool = False) -> None:
    """One row of panels per protocol (keyframes, dense), columns global / mean IoU."""
    protocols = list(dict.fromkeys(summary["protocol"]))
    figure, axes = plt.subplots(
        len(protocols), len(METRICS), figsize=(4.2 * len(METRICS), 3.2 * len(protocols)), squeeze=False
    )
    for row, protocol in enumerate(protocols):
        part = summary[summary["protocol"] == protocol]
        for col, (metric, title) in enumerate(METRICS.items()):
            axis = axes[row][col]
            for method, group in part.groupby("method", sort=False):
                group = group.sort_values(parameter)
                axis.plot(group[parameter], group[metric], marker="o", label=method)
            if log_x:
                axis.set_xscale("symlog", linthresh=0.5)
            values = sorted(set(part[parameter]))
            axis.set_xticks(values, [f"{v:g}" for v in values])
            axis.minorticks_off()
            axis.set_xlabel(label)
            axis.set_ylabel(title)
            axis.set_title(f"{protocol} protocol")
            axis.grid(alpha=0.3)
            axis.legend(fontsize=8)
    figure.tight_layout()
    save_figure(figure, path)

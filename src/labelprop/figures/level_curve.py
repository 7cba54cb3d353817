"""StreamGBH's hierarchy levels as curves of total supervoxels against Table 1's metrics, one
colour per scene, with ours and the controls as marked points."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.ticker import NullFormatter  # noqa: E402

from labelprop.evaluation.level_curve import CURVE_METRICS, POINTS  # noqa: E402
from labelprop.figures.common import save_figure  # noqa: E402

TITLES = {
    "ue_3d_median": "3D undersegmentation error, median (lower is better)",
    "accuracy_3d": "3D segmentation accuracy (higher is better)",
    "boundary_3d": "3D boundary recall (higher is better)",
    "switch_fraction": "3D points switching segment (lower is better)",
}
MARKERS = {"consistent": "*", "consistent_nocarry": "s", "independent": "x"}
LABELS = {
    "consistent": "ours",
    "consistent_nocarry": "ours, no carried segments",
    "independent": "independent (fresh ids)",
}


def level_curve_figure(points: pd.DataFrame, path: str | Path) -> None:
    """points: `curve_points` rows. One panel per metric of CURVE_METRICS, x = total supervoxels (log)."""
    scenes = list(dict.fromkeys(points["scene"]))
    colours = {scene: plt.get_cmap("tab10")(k % 10) for k, scene in enumerate(scenes)}
    figure, axes = plt.subplots(2, 2, figsize=(10, 7.5), squeeze=False)
    for axis, metric in zip(axes.ravel(), CURVE_METRICS):
        for scene in scenes:
            part = points[points["scene"] == scene]
            levels = part[part["method"] == "streamgbh"].sort_values("segments_total")
            axis.plot(
                levels["segments_total"],
                levels[metric],
                "-o",
                markersize=3,
                color=colours[scene],
                label=f"{scene}: StreamGBH levels",
            )
            for method in POINTS:
                row = part[part["method"] == method]
                axis.scatter(
                    row["segments_total"], row[metric], marker=MARKERS[method], s=70, color=colours[scene], zorder=3
                )
        for method in POINTS:  # one legend entry per method, in grey: the colour is the scene's
            axis.scatter([], [], marker=MARKERS[method], s=70, color="0.4", label=LABELS[method])
        axis.set_xscale("log")
        axis.xaxis.set_minor_formatter(NullFormatter())
        axis.set_xlabel("total supervoxels over the video")
        axis.set_ylabel(metric)
        axis.set_title(TITLES[metric], fontsize=9)
        axis.grid(alpha=0.3)
    axes[0][0].legend(fontsize=7)
    figure.tight_layout()
    save_figure(figure, path)

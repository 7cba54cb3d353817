"""Trajectory plot: estimated camera paths over ground truth, and ATE along the sequence."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from labelprop.figures.common import save_figure

COLORS = {"gt": "black", "odometry": "tab:blue", "rgbd_odometry": "tab:orange"}


def plot_trajectories(name: str, trajectories: dict, errors: dict, path: str | Path) -> None:
    """Top view on the plane of largest ground-truth motion (PCA), plus per-frame ATE where known.

    Estimated paths are drawn as stored (anchored at the first gt pose, not aligned), so drift shows.
    """
    reference = trajectories.get("gt", next(iter(trajectories.values())))
    centre = reference[:, :3, 3].mean(axis=0)
    _, _, axes_pca = np.linalg.svd(reference[:, :3, 3] - centre, full_matrices=False)
    figure, (top, ate) = plt.subplots(1, 2, figsize=(10, 4.2))
    for method, poses in trajectories.items():
        xy = (poses[:, :3, 3] - centre) @ axes_pca[:2].T
        label = method
        if method in errors and "ate_rmse_m" in errors[method]:
            label += f" (ATE {100 * errors[method]['ate_rmse_m']:.1f} cm)"
            ate.plot(np.asarray(errors[method]["ate_errors_m"]) * 100, color=COLORS.get(method), label=method)
        top.plot(xy[:, 0], xy[:, 1], color=COLORS.get(method), lw=2 if method == "gt" else 1.2, label=label)
    top.set_aspect("equal", adjustable="datalim")
    top.set_xlabel("first principal axis (m)")
    top.set_ylabel("second principal axis (m)")
    top.set_title(f"{name}: camera path")
    top.legend(fontsize=8)
    ate.set_xlabel("frame")
    ate.set_ylabel("position error after alignment (cm)")
    ate.set_title("absolute trajectory error")
    if ate.lines:
        ate.legend(fontsize=8)
    figure.tight_layout()
    save_figure(figure, path)

"""Reliability diagram of the propagated confidence: accuracy against confidence on the
evaluation frames, one panel per method, before (raw) and after the map fitted on the held-out
propagation keyframes. A calibrated method lies on the diagonal."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from labelprop.calibration.ece import RAW, expected_calibration_error, reliability  # noqa: E402
from labelprop.calibration.table import MethodCounts  # noqa: E402
from labelprop.figures.common import save_figure  # noqa: E402

BEFORE, AFTER = "tab:red", "tab:blue"
COLUMNS = 3


def _curve(axis, counts: np.ndarray, values: np.ndarray, colour: str, marker: str, label: str) -> None:
    table = reliability(counts, values)
    used = table["pixels"] > 0
    axis.plot(table["confidence"][used], table["accuracy"][used], color=colour, marker=marker, label=label)


def reliability_figure(methods: list[MethodCounts], path: str | Path) -> None:
    """Save the diagram; each panel's title carries the method and its ECE before -> after (%)."""
    rows = max(1, -(-len(methods) // COLUMNS))
    columns = min(COLUMNS, max(1, len(methods)))
    figure, axes = plt.subplots(rows, columns, figsize=(3.3 * columns, 3.3 * rows), squeeze=False)
    for axis in axes.flat[len(methods) :]:
        axis.remove()
    for axis, counts in zip(axes.flat, methods):
        mapped = counts.calibration()
        before = 100 * expected_calibration_error(counts.evaluation, RAW)
        after = 100 * expected_calibration_error(counts.evaluation, mapped)
        axis.plot([0, 1], [0, 1], color="0.6", linestyle="--", linewidth=1)
        _curve(axis, counts.evaluation, RAW, BEFORE, "o", "raw")
        _curve(axis, counts.evaluation, mapped, AFTER, "s", "calibrated")
        axis.set_xlim(0, 1)
        axis.set_ylim(0, 1)
        axis.set_aspect("equal")
        axis.set_title(f"{counts.method}\nECE {before:.1f} -> {after:.1f} %", fontsize=9)
        axis.set_xlabel("confidence", fontsize=8)
        axis.set_ylabel("accuracy", fontsize=8)
        axis.grid(alpha=0.3)
        axis.legend(fontsize=7, loc="lower right")
    figure.tight_layout()
    save_figure(figure, path)

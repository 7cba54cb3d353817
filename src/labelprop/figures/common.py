"""Shared figure helpers: headless backend, atomic saving, depth colouring."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from labelprop.io.atomic import atomic_path  # noqa: E402


def save_figure(figure, path: str | Path, dpi: int = 100) -> None:
    with atomic_path(path) as tmp:
        figure.savefig(tmp, dpi=dpi, format="png", bbox_inches="tight")
    plt.close(figure)


def colorize_depth(depth_m: np.ndarray, max_depth: float = 5.0) -> np.ndarray:
    """Depth to RGB with a perceptual colour map; missing depth is black."""
    scaled = np.clip(depth_m / max_depth, 0.0, 1.0)
    rgb = (plt.get_cmap("turbo")(scaled)[..., :3] * 255).astype(np.uint8)
    rgb[depth_m <= 0] = 0
    return rgb


def image_grid(rows: list[list[np.ndarray]], titles: list[str], row_labels: list[str], path: str | Path) -> None:
    """Save a grid of RGB images; `titles` head the columns, `row_labels` the rows."""
    n_rows, n_cols = len(rows), len(titles)
    height, width = rows[0][0].shape[:2]
    scale = 3.2 / width * 100
    figure, axes = plt.subplots(n_rows, n_cols, figsize=(n_cols * width * scale / 100, n_rows * height * scale / 100 + 0.3), squeeze=False)
    for r, row in enumerate(rows):
        for c, image in enumerate(row):
            axis = axes[r][c]
            axis.imshow(image, interpolation="nearest")
            axis.set_xticks([])
            axis.set_yticks([])
            if r == 0:
                axis.set_title(titles[c], fontsize=9)
            if c == 0:
                axis.set_ylabel(row_labels[r], fontsize=8)
    figure.tight_layout()
    save_figure(figure, path)

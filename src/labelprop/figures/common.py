"""Shared figure helpers: headless backend, atomic saving, depth colouring, panel geometry.

Every saved figure carries where its panels (axes) lie, in pixels of the PNG, as a text chunk
(`read_figure` returns it). A test, or a report that wants to point at one panel, then reads
the picture itself instead of guessing the layout from the file size or the code.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from labelprop.io.atomic import atomic_path  # noqa: E402

PANELS_KEY = "labelprop:panels"  # PNG text chunk holding the panel boxes as JSON


@dataclass(frozen=True)
class Panel:
    """One axes of a saved figure: grid position, its texts, and its box in PNG pixels."""

    row: int | None
    col: int | None
    title: str
    ylabel: str
    box: tuple[int, int, int, int]  # x0, y0, x1, y1 (exclusive), origin top left

    def crop(self, image: np.ndarray, margin: int = 0) -> np.ndarray:
        """The panel's pixels of `image`, `margin` pixels in from its frame."""
        x0, y0, x1, y1 = self.box
        return image[y0 + margin : y1 - margin, x0 + margin : x1 - margin]


def _panels(figure, bbox_inches, dpi: int) -> list[dict]:
    """Boxes of the figure's axes in pixels of the image saved with `bbox_inches` at `dpi`."""
    inches = figure.dpi_scale_trans.inverted()
    panels = []
    for axis in figure.axes:
        extent = axis.get_window_extent().transformed(inches)
        spec = axis.get_subplotspec()
        box = [
            (extent.x0 - bbox_inches.x0) * dpi,
            (bbox_inches.y1 - extent.y1) * dpi,
            (extent.x1 - bbox_inches.x0) * dpi,
            (bbox_inches.y1 - extent.y0) * dpi,
        ]
        panels.append(
            {
                "row": None if spec is None else spec.rowspan.start,
                "col": None if spec is None else spec.colspan.start,
                "title": axis.get_title(),
                "ylabel": axis.get_ylabel(),
                "box": [int(round(v)) for v in box],
            }
        )
    return panels


def save_figure(figure, path: str | Path, dpi: int = 100) -> None:
    """Save as PNG cropped to its content (as bbox_inches="tight"), with the panel boxes."""
    renderer = figure.canvas.get_renderer()
    figure.draw(renderer)  # applies the images' aspect ratios: the axes boxes are final
    bbox = figure.get_tightbbox(renderer).padded(plt.rcParams["savefig.pad_inches"])
    metadata = {PANELS_KEY: json.dumps(_panels(figure, bbox, dpi))}
    with atomic_path(path) as tmp:
        figure.savefig(tmp, dpi=dpi, format="png", bbox_inches=bbox, metadata=metadata)
    plt.close(figure)


def read_figure(path: str | Path) -> tuple[np.ndarray, list[Panel]]:
    """(H, W, 3) uint8 RGB pixels of a saved figure and its panels, in drawing order."""
    from PIL import Image

    with Image.open(path) as image:
        panels = json.loads(image.text.get(PANELS_KEY, "[]"))
        rgb = np.array(image.convert("RGB"))
    return rgb, [Panel(p["row"], p["col"], p["title"], p["ylabel"], tuple(p["box"])) for p in panels]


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
    figure, axes = plt.subplots(
        n_rows, n_cols, figsize=(n_cols * width * scale / 100, n_rows * height * scale / 100 + 0.3), squeeze=False
    )
    fill_grid(axes, rows, titles, row_labels)
    figure.tight_layout()
    save_figure(figure, path)


def fill_grid(axes, rows: list[list[np.ndarray]], titles: list[str], row_labels: list[str]) -> None:
    """Show every image in its axis, without ticks; titles over the first row, labels left of the first column."""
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

"""A look at the data: colour, depth, ground truth (or keyframe labels) and instances.

A synthetic sequence is shown beside real Kinect frames (7-Scenes redkitchen, colour and depth
with its holes) when those are on this machine, so a reader judges the renderer against a real
sensor at a glance; the sensor statistics behind that judgement are in
results/tables/sensor_realism.* (labelprop.realism.statistics).
"""

from __future__ import annotations

import textwrap
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

import cv2
import numpy as np

from labelprop.classes import ClassSet
from labelprop.figures.common import colorize_depth, fill_grid, plt, save_figure
from labelprop.io import FrameStore
from labelprop.shared_data import ENV_VAR, REDKITCHEN, shared_data_root


def instance_colors(instances: np.ndarray) -> np.ndarray:
    """Stable pseudo-random colour per instance id."""
    rng = np.random.default_rng(0)
    table = rng.integers(40, 256, size=(int(instances.max()) + 1, 3), dtype=np.uint8)
    table[0] = 0
    return table[instances]


def real_frames_dir() -> Path:
    """Where the real 7-Scenes frames shown beside synthetic ones are looked for."""
    return shared_data_root().joinpath(*REDKITCHEN)


@dataclass
class Panels:
    """Everything the figure shows, before it is drawn (tests look at the panels themselves)."""

    rows: list = field(default_factory=list)  # one list of RGB images per row
    titles: list = field(default_factory=list)  # column headings
    labels: list = field(default_factory=list)  # row headings
    caption: str = ""
    real: Optional[Path] = None  # the real frames shown, None when left out


def _fit(image: np.ndarray, size: tuple[int, int], nearest: bool) -> np.ndarray:
    """Resize to the store's (width, height); depth with nearest neighbours so holes stay holes."""
    if image.shape[1] == size[0] and image.shape[0] == size[1]:
        return image
    return cv2.resize(image, size, interpolation=cv2.INTER_NEAREST if nearest else cv2.INTER_AREA)


def frame_panels(store: FrameStore, classes: ClassSet, n_frames: int, real_dir: Path | None | str = "auto") -> Panels:
    """Panels of `n_frames` frames spread over the sequence; for a synthetic sequence, real frames
    from `real_dir` ("auto": real_frames_dir(); None: none) in extra columns when they exist."""
    from labelprop.realism.statistics import open_source, sample_ids

    ids = store.frame_ids
    picks = sample_ids(ids, max(1, n_frames))
    synthetic = store.meta.dataset == "synthetic"
    looked_at = real_frames_dir() if real_dir == "auto" else (Path(real_dir) if real_dir is not None else None)
    real = None
    if synthetic and looked_at is not None and looked_at.is_dir() and any(looked_at.glob("frame-*.color.*")):
        real = open_source(looked_at)
    real_picks = sample_ids(real.frame_ids, len(picks)) if real is not None else []
    label_title = "ground truth" if store.meta.has_gt else "keyframe labels"
    titles = ["colour", "depth", label_title] + (["instances"] if store.meta.has_instances else [])
    if real is not None:
        titles += ["real colour (7-Scenes)", "real depth (7-Scenes)"]
    rows = []
    for i, frame_id in enumerate(picks):
        row = [store.color(frame_id), colorize_depth(store.depth_m(frame_id))]
        if store.meta.has_gt:
            row.append(classes.colorize(store.gt(frame_id)))
        elif frame_id in store.keyframes:
            row.append(classes.colorize(store.label(frame_id)))
        else:
            row.append(np.zeros_like(row[0]))
        if store.meta.has_instances:
            row.append(instance_colors(store.instances(frame_id)))
        if real is not None:
            color, depth_mm = real.load(real_picks[i])
            row.append(_fit(color, store.size, nearest=False))
            row.append(colorize_depth(_fit(depth_mm, store.size, nearest=True).astype(np.float32) * 0.001))
        rows.append(row)
    labels = [f"{f}{' (KF)' if f in store.keyframes else ''}" for f in picks]
    if real is not None:
        labels = [f"{label}\nreal {r}" for label, r in zip(labels, real_picks)]
    width, height = store.size
    caption = (
        f"Sequence {store.name} ({store.meta.dataset}, {width}x{height}): colour, depth (black: no measurement), "
        f"{label_title}{', instances' if store.meta.has_instances else ''}."
    )
    if real is not None:
        caption += (
            f" Beside it, real Kinect frames of 7-Scenes redkitchen (frames {', '.join(real_picks)}, "
            f"{real.intrinsics.width}x{real.intrinsics.height} shown at {width}x{height}): colour and depth "
            "with its holes (black). Sensor statistics of both: results/tables/sensor_realism.md."
        )
    elif synthetic and looked_at is None:
        caption += " No real frames were asked for beside it."
    elif synthetic:
        caption += (
            f" Real 7-Scenes frames not found at {looked_at} (set {ENV_VAR} to a folder holding "
            f"{REDKITCHEN[0]}/): the real columns are left out."
        )
    return Panels(rows, titles, labels, caption, None if real is None else real.where)


def draw_panels(panels: Panels, path) -> None:
    """Save the grid of panels with its caption under it."""
    n_rows, n_cols = len(panels.rows), len(panels.titles)
    height, width = panels.rows[0][0].shape[:2]
    panel_w, panel_h = 3.2, 3.2 * height / width
    caption = textwrap.fill(panels.caption, width=max(40, int(n_cols * panel_w * 14)))
    caption_h = 0.18 * (caption.count("\n") + 1) + 0.2
    figure, axes = plt.subplots(
        n_rows, n_cols, figsize=(n_cols * panel_w, n_rows * panel_h + 0.3 + caption_h), squeeze=False
    )
    fill_grid(axes, panels.rows, panels.titles, panels.labels)
    figure.tight_layout(rect=(0, caption_h / figure.get_figheight(), 1, 1))
    figure.text(0.01, 0.01, caption, fontsize=8, ha="left", va="bottom")
    save_figure(figure, path)


def frames_figure(
    store: FrameStore, classes: ClassSet, n_frames: int, path, real_dir: Path | None | str = "auto"
) -> str:
    """Draw the frames figure to `path`; returns its caption (which says whether real frames are in it)."""
    panels = frame_panels(store, classes, n_frames, real_dir)
    draw_panels(panels, path)
    return panels.caption

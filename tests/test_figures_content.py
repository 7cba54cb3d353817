"""Figures read back as pictures: each figure is drawn from tiny synthetic inputs whose labels
differ from frame to frame and from method to method, the PNG is read back with its panel
boxes (labelprop.figures.common.read_figure), and every panel is checked for what it must
show: label panels the class colours of exactly that frame's labels (so a swapped frame, a
wrong palette or an empty panel fails), no panel blank, plots the colour of every line.
"""

from __future__ import annotations

from dataclasses import dataclass

import matplotlib
import numpy as np
import pandas as pd
import pytest

from labelprop.classes import ClassSet
from labelprop.config.mapping import MappingConfig, MappingFigureConfig
from labelprop.figures.common import read_figure
from labelprop.figures.fig5 import Reappearance, fig5_strip
from labelprop.figures.input_frames import instance_colors
from labelprop.figures.maps import look_at, map_figure
from labelprop.figures.propagation import propagation_figure
from labelprop.figures.segmentation import segmentation_figure
from labelprop.figures.segnet import segnet_figure
from labelprop.figures.sweep import sweep_figure
from labelprop.figures.trajectory import COLORS, plot_trajectories
from labelprop.geometry import Intrinsics
from labelprop.io import FrameStore, FrameStoreWriter, SequenceMeta, write_label

CLASSES = ClassSet.from_dict(
    {
        "name": "figures",
        "classes": [
            {"name": "unknown", "color": [0, 0, 0]},
            {"name": "wall", "color": [200, 30, 30]},
            {"name": "floor", "color": [30, 160, 30]},
            {"name": "chair", "color": [40, 60, 220]},
            {"name": "table", "color": [230, 200, 20]},
            {"name": "window", "color": [20, 210, 220]},
            {"name": "bed", "color": [180, 40, 200]},
        ],
    }
)
W, H, N = 16, 12, 6
MARGIN = 3  # pixels kept clear of a panel's frame (spines, their antialiasing)


# --- checks on the pixels of one panel --------------------------------------------------
def share(pixels: np.ndarray, colour, tolerance: int = 0) -> float:
    """Fraction of the pixels within `tolerance` (per channel) of `colour`."""
    near = np.abs(pixels.reshape(-1, 3).astype(int) - np.asarray(colour, int)).max(axis=1) <= tolerance
    return float(near.mean())


def assert_not_blank(pixels: np.ndarray, what: str) -> None:
    flat = pixels.reshape(-1, 3)
    assert len(np.unique(flat, axis=0)) > 1 and flat.std(axis=0).max() > 5, f"{what} is blank"


def cells(panel, image: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """The colour at the centre of each cell of an image of `shape` (rows, columns) drawn to
    fill the panel: one sample per source pixel, compared with what was drawn."""
    x0, y0, x1, y1 = panel.box
    rows = (y0 + (np.arange(shape[0]) + 0.5) * (y1 - y0) / shape[0]).astype(int)
    cols = (x0 + (np.arange(shape[1]) + 0.5) * (x1 - x0) / shape[1]).astype(int)
    return image[rows[:, None], cols[None, :]]


def assert_shows(panel, image: np.ndarray, expected: np.ndarray, what: str) -> None:
    """The panel is not blank and shows `expected` (H, W, 3) pixel for pixel (95 % of cells:
    the panel box is known to a pixel)."""
    assert_not_blank(panel.crop(image, MARGIN), what)
    agree = np.mean(np.all(cells(panel, image, expected.shape[:2]) == expected, axis=-1))
    assert agree >= 0.95, f"{what}: {agree:.0%} of the cells show the expected colour"


def assert_shows_labels(panel, image: np.ndarray, labels: np.ndarray, what: str) -> None:
    """The panel shows `labels` in the class palette, each pixel in its class's colour."""
    assert_shows(panel, image, CLASSES.colorize(labels), what)


def grid(path) -> tuple[np.ndarray, dict]:
    """Pixels of a saved figure and its panels by (row, column)."""
    image, panels = read_figure(path)
    assert panels, f"{path} carries no panel boxes"
    return image, {(p.row, p.col): p for p in panels}


# --- tiny inputs ------------------------------------------------------------------------
def frame_labels(i: int) -> np.ndarray:
    """Three vertical bands whose classes change with the frame, so frames are told apart."""
    labels = np.empty((H, W), np.uint8)
    labels[:, :6], labels[:, 6:11], labels[:, 11:] = 1 + i % 6, 1 + (i + 2) % 6, 1 + (i + 4) % 6
    return labels


def frame_color(i: int) -> np.ndarray:
    y, x = np.mgrid[:H, :W]
    return np.dstack([x * 15, y * 20, np.full((H, W), 40 * i)]).astype(np.uint8)


def instances(i: int) -> np.ndarray:
    """Instance 5 is a block in frames 0, 4 and 5, gone in frames 1 to 3."""
    ids = np.where(np.arange(W)[None, :] < 8, 1, 2).repeat(H, axis=0).astype(np.uint16)
    if i in (0, 4, 5):
        ids[3:9, 4:12] = 5
    return ids


def write_tiny_store(root, keyframes=("000000", "000003")) -> FrameStore:
    meta = SequenceMeta(
        name=root.name,
        dataset="test",
        intrinsics=Intrinsics(W, H, 20.0, 20.0, 7.5, 5.5),
        class_set=CLASSES.name,
        keyframes=list(keyframes),
    )
    with FrameStoreWriter(root, meta, CLASSES.palette) as writer:
        for i in range(N):
            fid = f"{i:06d}"
            labels = frame_labels(i)
            writer.add_frame(
                fid,
                0.1 * i,
                frame_color(i),
                np.full((H, W), 1500, np.uint16),
                gt=labels,
                instances=instances(i),
                label=labels if fid in keyframes else None,
            )
    return FrameStore(root)


@dataclass
class Run:
    """A propagation run as the figures use it: its frames and their labels."""

    frames: list[str]
    shift: int  # the run's labels: the frame's labels with every class id moved by `shift`

    def labels(self, frame_id: str) -> np.ndarray:
        labels = frame_labels(int(frame_id))
        return ((labels - 1 + self.shift) % 6 + 1).astype(np.uint8)


@pytest.fixture()
def store(tmp_path) -> FrameStore:
    return write_tiny_store(tmp_path / "seq")


# --- the figures ------------------------------------------------------------------------
def test_propagation_figure_shows_each_frames_ground_truth_and_each_runs_labels(store, tmp_path):
    propagated = [f for f in store.frame_ids if f not in store.keyframes]
    runs = {"projection": Run(propagated, 1), "optical flow": Run(propagated, 3)}
    propagation_figure(store, CLASSES, runs, ["000002"], 3, tmp_path / "fig.png")
    image, panels = grid(tmp_path / "fig.png")
    rows = sorted({r for r, _ in panels})
    assert len(rows) == 3 and [panels[0, c].title for c in range(4)] == ["RGB", "GT", "projection", "optical flow"]
    for r in rows:
        frame = panels[r, 0].ylabel.split()[0]
        assert frame in propagated
        assert_shows(panels[r, 0], image, store.color(frame), f"RGB of {frame}")
        assert_shows_labels(panels[r, 1], image, store.gt(frame), f"GT of {frame}")
        for c, run in enumerate(runs.values(), start=2):
            assert_shows_labels(panels[r, c], image, run.labels(frame), f"{panels[0, c].title} of {frame}")


def test_fig5_strip_outlines_the_instance_and_shows_each_runs_labels(store, tmp_path):
    event = Reappearance(store.name, 5, ["000000", "000002", "000004", "000005"], "000000", "000004", ())
    runs = {
        "optical flow": Run(["000001", "000002", "000004", "000005"], 2),
        "projection": Run(["000001", "000002", "000004", "000005"], 0),
    }
    accuracy = fig5_strip(store, CLASSES, event, runs, tmp_path / "fig5.png")
    assert accuracy["projection"]["000004"] == 1.0 and accuracy["optical flow"]["000004"] == 0.0
    image, panels = grid(tmp_path / "fig5.png")
    assert [panels[r, 0].ylabel for r in range(3)] == ["RGB", "optical flow", "projection"]
    for c, frame in enumerate(event.frames):
        rgb = panels[0, c].crop(image, MARGIN)
        assert_not_blank(rgb, f"RGB of {frame}")
        outlined = share(rgb, (255, 255, 0), tolerance=30)
        assert (outlined > 0.01) == (frame in ("000000", "000004", "000005")), (frame, outlined)
        for r, run in enumerate(runs.values(), start=1):
            expected = run.labels(frame) if frame in run.frames else store.label(frame)  # the keyframe's own labels
            assert_shows_labels(panels[r, c], image, expected, f"{panels[r, 0].ylabel} of {frame}")


def test_segnet_figure_shows_the_annotation_and_each_models_prediction(store, tmp_path):
    models = {"gt": 1, "gt+prop-small": 2, "gt+prop-large": 4}
    predictions = {}
    for model, shift in models.items():
        for frame in store.keyframes:
            write_label(tmp_path / model / store.name / f"{frame}.png", Run([], shift).labels(frame), CLASSES.palette)
        predictions[model] = tmp_path / model
    segnet_figure([store], predictions, CLASSES, 2, tmp_path / "fig6.png")
    image, panels = grid(tmp_path / "fig6.png")
    assert [panels[0, c].title for c in range(5)][:2] == ["RGB", "ground truth"]
    for r, frame in enumerate(store.keyframes):
        assert panels[r, 0].ylabel == f"{store.name} {frame}"
        assert_shows(panels[r, 0], image, store.color(frame), f"RGB of {frame}")
        assert_shows_labels(panels[r, 1], image, store.label(frame), f"annotation of {frame}")
        for c, shift in enumerate(models.values(), start=2):
            assert_shows_labels(panels[r, c], image, Run([], shift).labels(frame), f"{panels[0, c].title} of {frame}")


@dataclass
class Segmented:
    """A segmented sequence as the figure uses it: (N, H, W) segment ids."""

    labels: np.ndarray


def test_segmentation_figure_colours_each_methods_segments(store, tmp_path):
    bands = np.stack([frame_labels(i).astype(np.uint32) for i in range(N)])
    methods = {"StreamGBH": Segmented(bands), "consistent": Segmented(bands + 10)}
    segmentation_figure(store, methods, 3, tmp_path / "segments.png")
    image, panels = grid(tmp_path / "segments.png")
    picks = [int(panels[0, c].title.split()[-1]) for c in range(3)]
    assert [panels[r, 0].ylabel for r in range(4)] == ["colour", "StreamGBH", "consistent", "instances (ground truth)"]
    for c, k in enumerate(picks):
        assert_shows(panels[0, c], image, store.color(store.frame_ids[k]), f"colour of frame {k}")
        shown = [
            (methods["StreamGBH"].labels[k], 1),
            (methods["consistent"].labels[k], 2),
            (store.instances(store.frame_ids[k]), 3),
        ]
        for segments, r in shown:
            assert_shows(panels[r, c], image, instance_colors(segments), f"{panels[r, 0].ylabel} of frame {k}")


def test_map_figure_renders_each_labelling_in_its_class_colours(tmp_path):
    # a wall 3 m in front of a camera looking along +x (z up): left half wall, right half window
    y, z = np.meshgrid(np.arange(-1.0, 1.0, 0.04), np.arange(0.0, 2.0, 0.04))
    centroid = np.column_stack([np.full(y.size, 3.0), y.ravel(), z.ravel()])
    truth = np.where(centroid[:, 1] > 0, CLASSES.names.index("wall"), CLASSES.names.index("window")).astype(np.uint8)
    arrays = {
        "centroid": centroid,
        "color": np.tile([90.0, 120.0, 150.0], (len(centroid), 1)) + centroid[:, 2:] * 40,
        "truth": truth,
        "baseline": np.full_like(truth, CLASSES.names.index("floor")),
        "ours": truth,
    }
    poses = {f: look_at(np.array([0.0, 0.0, 1.0]), np.array([3.0, 0.0, 1.0])) for f in ("a", "b", "c")}
    params = MappingConfig(
        voxel_size=0.04, figure=MappingFigureConfig(width=96, height=72, back_off_m=1.0, raise_m=0.5)
    )
    map_figure(
        arrays,
        poses,
        list(poses),
        CLASSES,
        params,
        Intrinsics(64, 48, 50.0, 50.0, 31.5, 23.5),
        tmp_path / "map.png",
        "seq",
    )
    image, panels = grid(tmp_path / "map.png")
    assert [panels[0, c].title.split()[0] for c in range(4)] == ["colour", "ground", "majority", "dense"]
    assert panels[0, 3].title == "dense CRF (100.0 %)" and panels[0, 2].title == "majority vote (0.0 %)"
    assert_not_blank(panels[0, 0].crop(image, MARGIN), "map colours")
    for c, key in ((1, "truth"), (2, "baseline"), (3, "ours")):
        pixels = panels[0, c].crop(image, MARGIN)
        assert_not_blank(pixels, key)
        for class_id, colour in enumerate(CLASSES.colors):
            shown = share(pixels, colour)
            assert (shown > 0.02) == (class_id in arrays[key]), (key, CLASSES.names[class_id], shown)


def test_sweep_figure_draws_every_method_in_every_panel_at_its_height(tmp_path):
    rows = []
    for protocol in ("keyframes", "dense"):
        for potts in (0.0, 1.0, 5.0):
            rows.append(
                {
                    "protocol": protocol,
                    "method": "projection",
                    "potts": potts,
                    "global": 80 + potts,
                    "mean_iou": 60 + potts,
                }
            )
            rows.append(
                {
                    "protocol": protocol,
                    "method": "optical_flow",
                    "potts": potts,
                    "global": 40 - potts,
                    "mean_iou": 20 - potts,
                }
            )
    sweep_figure(pd.DataFrame(rows), "potts", "Potts weight b", tmp_path / "sweep.png", log_x=True)
    image, panels = grid(tmp_path / "sweep.png")
    assert sorted(panels) == [(0, 0), (0, 1), (1, 0), (1, 1)]
    assert [panels[r, 0].title for r in range(2)] == ["keyframes protocol", "dense protocol"]
    cycle = [matplotlib.colors.to_rgb(c) for c in matplotlib.rcParams["axes.prop_cycle"].by_key()["color"][:2]]
    projection, flow = (tuple(int(round(255 * v)) for v in colour) for colour in cycle)
    for key, panel in panels.items():
        pixels = panel.crop(image, MARGIN)
        assert_not_blank(pixels, f"sweep panel {key}")
        heights = []
        for colour in (projection, flow):
            rows_hit = np.nonzero(np.abs(pixels.astype(int) - colour).max(axis=2) <= 10)[0]
            assert rows_hit.size > 50, (key, colour, rows_hit.size)
            heights.append(np.median(rows_hit))
        assert heights[0] < heights[1], f"panel {key}: projection (higher scores) is drawn below optical flow"


def test_trajectory_figure_draws_every_path_and_its_error(tmp_path):
    angles = np.linspace(0, np.pi, 20)

    def path(radius):
        poses = np.repeat(np.eye(4)[None], len(angles), axis=0)
        poses[:, 0, 3], poses[:, 1, 3] = radius * np.cos(angles), radius * np.sin(angles)
        return poses

    trajectories = {"gt": path(1.0), "odometry": path(1.1), "rgbd_odometry": path(0.8)}
    errors = {
        m: {"ate_rmse_m": abs(r - 1.0), "ate_errors_m": list(np.linspace(0, abs(r - 1.0), 20))}
        for m, r in (("odometry", 1.1), ("rgbd_odometry", 0.8))
    }
    plot_trajectories("seq", trajectories, errors, tmp_path / "trajectory.png")
    image, panels = grid(tmp_path / "trajectory.png")
    top, ate = panels[0, 0], panels[0, 1]
    assert top.title == "seq: camera path" and ate.title == "absolute trajectory error"
    for method, colour in COLORS.items():
        rgb = tuple(int(round(255 * v)) for v in matplotlib.colors.to_rgb(colour))
        assert share(top.crop(image, MARGIN), rgb, tolerance=10) > 0.002, f"camera path of {method} is not drawn"
        in_ate = share(ate.crop(image, MARGIN), rgb, tolerance=10)
        assert (in_ate > 0.002) == (method in errors), f"ATE of {method}: {in_ate:.2%} of the panel"


def test_fig5_frames_snap_to_the_frames_every_run_labelled():
    from labelprop.figures.fig5 import snap_to_labelled

    ids = [f"{i:06d}" for i in range(20)]
    event = Reappearance("s", 3, ["000002", "000007", "000011", "000016"], "000002", "000011", (0,))
    snapped = snap_to_labelled(event, ids, {"000000", "000005", "000010", "000015"})
    assert snapped.frames == ["000000", "000005", "000010", "000015"]
    assert (snapped.left, snapped.back) == ("000000", "000010")
    assert snap_to_labelled(event, ids, set()) is event

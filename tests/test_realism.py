"""Sensor statistics (labelprop.realism.statistics): known answers on tiny stores built here, the
real 7-Scenes reference in config/realism/, and the frames figure beside real frames."""

from __future__ import annotations

import math
import re
from pathlib import Path

import cv2
import numpy as np
import pytest
import yaml

from labelprop.classes import ClassSet
from labelprop.errors import InputError
from labelprop.geometry import Intrinsics
from labelprop.io import FrameStoreWriter, SequenceMeta
from labelprop.realism import __main__ as realism_cli
from labelprop.realism import comparison
from labelprop.realism import statistics as realism

REPO = Path(__file__).resolve().parents[1]
REFERENCE = REPO / "config" / "realism" / "reference.yaml"
W, H = 160, 120


def write_store(path: Path, depths, colors=None, poses=None, keyframes=(), timestamps=None) -> Path:
    """A frame store of the given depth (mm) frames; grey colour and no poses unless given."""
    n = len(depths)
    width, height = depths[0].shape[1], depths[0].shape[0]
    meta = SequenceMeta(
        name=path.name,
        dataset="test",
        intrinsics=Intrinsics(width, height, 150.0, 150.0, (width - 1) / 2, (height - 1) / 2),
        class_set="paper1",
        keyframes=[f"{k:06d}" for k in keyframes],
    )
    with FrameStoreWriter(path, meta) as writer:
        for i in range(n):
            color = colors[i] if colors is not None else np.full((height, width, 3), 128, np.uint8)
            label = np.ones((height, width), np.uint8) if i in keyframes else None
            writer.add_frame(
                f"{i:06d}",
                timestamps[i] if timestamps is not None else i / 30.0,
                color,
                depths[i].astype(np.uint16),
                label=label,
                pose=None if poses is None else poses[i],
            )
    return path


def rotation_z(degrees: float) -> np.ndarray:
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


@pytest.mark.parametrize("sigma_mm", [3.0, 8.0])
@pytest.mark.parametrize("tilted", [False, True])
def test_plane_at_two_metres_gives_its_noise_back(tmp_path, sigma_mm, tilted):
    rng = np.random.default_rng(0)
    u, v = np.meshgrid(np.arange(W), np.arange(H))
    # a plane seen head-on at 2 m, or tilted (1/z linear in the pixel: 1.8 m to 2.3 m across the image)
    inverse = 1 / 2.0 + (0.0006 * (u - W / 2) + 0.0003 * (v - H / 2) if tilted else 0)
    depths = [np.round(1000 / inverse + rng.normal(0, sigma_mm, (H, W))) for _ in range(3)]
    stats = realism.measure_path(write_store(tmp_path / "plane", depths), frames=3)
    assert stats.values["depth_noise_std_mm_at_2m"] == pytest.approx(sigma_mm, rel=0.10)


def test_noise_ignores_patches_across_a_depth_edge_and_outside_the_band(tmp_path):
    rng = np.random.default_rng(1)
    depth = 2000 + rng.normal(0, 4.0, (H, W))
    depth[:, 50:53] = 2400  # a thin step: patches across it are not planar
    depth[:, 120:] = 3500  # outside 1.5-2.5 m: not counted
    stats = realism.measure_path(write_store(tmp_path / "edge", [np.round(depth)]), frames=1)
    assert stats.values["depth_noise_std_mm_at_2m"] == pytest.approx(4.0, rel=0.10)


def test_missing_fraction_is_the_fraction_of_zeros(tmp_path):
    rng = np.random.default_rng(2)
    depths = []
    for fraction in (0.1, 0.3):
        depth = np.full(H * W, 2000)
        depth[rng.choice(H * W, int(fraction * H * W), replace=False)] = 0
        depths.append(depth.reshape(H, W))
    stats = realism.measure_path(write_store(tmp_path / "holes", depths), frames=2)
    assert stats.values["depth_missing_fraction"] == pytest.approx(0.2, abs=1e-9)


@pytest.mark.parametrize("k", [0, 2, 5])
def test_depth_edges_shifted_k_pixels_from_colour_edges_give_k(tmp_path, k):
    color = np.full((H, W, 3), 40, np.uint8)
    color[:, 80:] = 200  # a vertical colour step between columns 79 and 80
    color[:30] = 40  # a horizontal colour step between rows 29 and 30 (right half only)
    depth = np.full((H, W), 3000)
    depth[30 + k :, 80 + k :] = 1500  # the near box's depth, shifted by k right and k down
    depth[:, :4] = 0  # holes are not depth edges
    stats = realism.measure_path(write_store(tmp_path / f"edge{k}", [depth], colors=[color]), frames=1)
    assert stats.values["depth_color_edge_offset_px"] == pytest.approx(k, abs=0.01)


def test_known_poses_give_known_motion_per_frame(tmp_path):
    n = 6
    poses = []
    for i in range(n):
        pose = np.eye(4)
        pose[:3, :3] = rotation_z(1.5 * i)
        pose[:3, 3] = [0.012 * i, 0.005 * i, 0.0]  # 13 mm per frame in the world
        poses.append(pose)
    depths = [np.full((H, W), 2000) for _ in range(n)]
    stats = realism.measure_path(write_store(tmp_path / "moving", depths, poses=poses), frames=2)
    assert stats.values["translation_per_frame_mm"] == pytest.approx(13.0, rel=1e-6)
    assert stats.values["rotation_per_frame_deg"] == pytest.approx(1.5, rel=1e-6)


def test_keyframe_timestamps_give_the_spacing(tmp_path):
    stamps = [0.1 * i for i in range(11)]
    depths = [np.full((H, W), 2000) for _ in stamps]
    stats = realism.measure_path(
        write_store(tmp_path / "kf", depths, keyframes=(0, 4, 10), timestamps=stamps), frames=2
    )
    assert stats.values["seconds_between_keyframes"] == pytest.approx(0.5)


def test_sharpness_falls_with_blur(tmp_path):
    rng = np.random.default_rng(3)
    sharp = rng.integers(0, 256, (H, W, 3), dtype=np.uint8)
    blurred = cv2.GaussianBlur(sharp, (7, 7), 2.0)
    depth = np.full((H, W), 2000)
    a = realism.measure_path(write_store(tmp_path / "sharp", [depth], colors=[sharp]), frames=1)
    b = realism.measure_path(write_store(tmp_path / "blur", [depth], colors=[blurred]), frames=1)
    assert a.values["color_sharpness"] > 10 * b.values["color_sharpness"] > 0


def test_statistics_without_poses_or_keyframes_are_nan_with_a_reason(tmp_path, caplog):
    stats = realism.measure_path(write_store(tmp_path / "bare", [np.full((H, W), 2000)] * 2), frames=2)
    for name in ("translation_per_frame_mm", "rotation_per_frame_deg", "seconds_between_keyframes"):
        assert math.isnan(stats.values[name]) and stats.reasons[name]
    assert "seconds_between_keyframes is NaN" in caplog.text
    assert stats.values["depth_missing_fraction"] == 0.0


@pytest.mark.parametrize("blank", ["no_depth_folder", "all_zero"])
def test_store_without_depth_stops_naming_it_and_writes_nothing(tmp_path, blank, capsys):
    good = write_store(tmp_path / "good", [np.full((H, W), 2000)])
    bad = write_store(tmp_path / "bad", [np.zeros((H, W))] * 2)
    if blank == "no_depth_folder":
        for file in (bad / "depth").iterdir():
            file.unlink()
        (bad / "depth").rmdir()
    with pytest.raises(InputError, match=re.escape(str(bad))):
        realism.measure_path(bad)
    out = tmp_path / "stats.json"
    assert realism_cli.main([str(good), str(bad), "--json", str(out)]) == 2
    assert not out.exists()
    captured = capsys.readouterr()
    assert str(bad) in captured.err and captured.out == ""


def test_command_prints_a_table_and_writes_json(tmp_path, capsys):
    store = write_store(tmp_path / "one", [np.full((H, W), 2000)] * 3)
    out = tmp_path / "stats.json"
    assert realism_cli.main([str(store), "--frames", "2", "--json", str(out)]) == 0
    printed = capsys.readouterr().out
    assert all(name in printed for name in realism.STATISTICS)
    record = yaml.safe_load(out.read_text())[0]
    assert record["frames_sampled"] == 2 and record["values"]["seconds_between_keyframes"] is None


def test_table_one_keyframe_spacing():
    from labelprop.paper_numbers import PAPER1_TABLE1

    expected = np.mean(
        [
            f / kf / 30
            for f, kf in [
                (1869, 82),
                (2063, 24),
                (3322, 49),
                (5444, 109),
                (2675, 56),
                (961, 25),
                (1003, 23),
                (1906, 13),
            ]
        ]
    )
    assert realism.keyframe_spacing_from_table(PAPER1_TABLE1) == pytest.approx(expected)
    reference = yaml.safe_load(REFERENCE.read_text())
    assert reference["reference"]["seconds_between_keyframes"] == pytest.approx(expected, rel=1e-5)


def test_reference_is_in_the_composed_config():
    from labelprop.config.compose import compose_config

    config = compose_config(["experiment=smoke"])["realism"]
    assert config["tolerance"] == 0.25
    assert set(config["reference"]) == set(realism.STATISTICS)
    assert all(config["source"][key] for key in ("dataset", "frames", "date", "command", "keyframes"))


def test_real_sevenscenes_statistics_match_the_reference(shared_data):
    source = shared_data / "7scenes-redkitchen" / "data"
    if not source.is_dir():
        pytest.skip(f"real 7-Scenes frames not found at {source}")
    reference = yaml.safe_load(REFERENCE.read_text())
    frames = int(re.match(r"(\d+) of", reference["source"]["frames"]).group(1))
    stats = realism.measure_path(source, frames=frames)
    for name in realism.STATISTICS:
        if name == "seconds_between_keyframes":  # 7-Scenes has no annotations: Table I gives it
            assert math.isnan(stats.values[name])
            continue
        assert stats.values[name] == pytest.approx(reference["reference"][name], rel=0.05), name


# --- the frames figure ---------------------------------------------------------------------


def test_frames_figure_panels_show_the_data_and_class_colours(tmp_path, synthetic_store, monkeypatch):
    from labelprop.figures.input_frames import frame_panels, frames_figure

    monkeypatch.setenv("LABELPROP_SHARED_DATA", str(tmp_path / "nowhere"))
    config = yaml.safe_load((REPO / "config" / "classes" / "paper1.yaml").read_text())
    classes = ClassSet.from_dict(config)
    panels = frame_panels(synthetic_store, classes, 2)
    assert panels.real is None and "not found" in panels.caption
    labels_column = panels.titles.index("ground truth")
    for row in panels.rows:
        for image in row:
            assert image.std() > 0, "a blank panel"
        colours = {tuple(c) for c in row[labels_column].reshape(-1, 3)}
        assert len(colours & set(classes.colors[1:])) >= 2
    out = tmp_path / "frames.png"
    frames_figure(synthetic_store, classes, 2, out)
    image = cv2.cvtColor(cv2.imread(str(out)), cv2.COLOR_BGR2RGB)
    found = {tuple(c) for c in np.unique(image.reshape(-1, 3), axis=0)}
    assert len(found & set(classes.colors[1:])) >= 2


def test_frames_figure_puts_real_frames_beside_synthetic_ones(shared_data, synthetic_store, monkeypatch):
    from labelprop.figures.input_frames import frame_panels

    if not (shared_data / "7scenes-redkitchen" / "data").is_dir():
        pytest.skip("real 7-Scenes frames not found")
    monkeypatch.setenv("LABELPROP_SHARED_DATA", str(shared_data))
    classes = ClassSet.from_dict(yaml.safe_load((REPO / "config" / "classes" / "paper1.yaml").read_text()))
    panels = frame_panels(synthetic_store, classes, 2)
    assert panels.real is not None and "7-Scenes" in panels.caption
    real_depth = panels.titles.index("real depth (7-Scenes)")
    for row in panels.rows:
        assert all(image.std() > 0 for image in row)
        assert np.any(np.all(row[real_depth] == 0, axis=-1)), "the real depth's holes are shown black"


def test_comparison_table_verdicts_notes_and_identical_bytes(tmp_path):
    from labelprop.config.compose import compose_config
    from labelprop.io.tables import write_table

    config = compose_config(["experiment=smoke"])["realism"]
    reference = config["reference"]

    def stats(name, scale, reasons=None):
        values = {k: reference[k] * scale for k in realism.STATISTICS}
        if reasons:
            values.update({k: math.nan for k in reasons})
        return realism.SensorStatistics(name, name, 3, 3, values, reasons or {})

    synthetic = [stats("a", 1.1), stats("b", 1.3, {"seconds_between_keyframes": "1 annotated keyframes (need two)"})]
    table, notes = comparison.comparison_table(synthetic, [stats("clean", 2.0)], config, (160, 120))
    assert list(table.columns) == [
        "statistic",
        "real_reference",
        "synthetic",
        "synthetic_clean",
        "ratio",
        "within_tolerance",
    ]
    row = table.set_index("statistic").loc["depth_noise_std_mm_at_2m"]
    assert row["ratio"] == pytest.approx(1.2) and row["within_tolerance"] == "yes"
    assert table.set_index("statistic").loc["seconds_between_keyframes", "ratio"] == pytest.approx(1.1)
    assert "Outside tolerance" not in notes and "is NaN (1 annotated keyframes" in notes and "160x120" in notes
    _, far_notes = comparison.comparison_table([stats("a", 1.5)], [stats("clean", 1.0)], config)
    assert far_notes.count("above the +/-25% tolerance") == len(realism.STATISTICS)
    # a statistic outside tolerance carries its known reason from the config, the others none
    assert far_notes.count("Why: ") == len(config["known_gaps"]) > 0
    assert f"Why: {config['known_gaps']['color_sharpness']}" in far_notes
    outputs = []
    for run in ("1", "2"):
        table, notes = comparison.comparison_table(synthetic, [stats("clean", 2.0)], config, (160, 120))
        write_table(table, tmp_path / f"{run}.csv", tmp_path / f"{run}.md", title="t", notes=notes)
        outputs.append(((tmp_path / f"{run}.csv").read_bytes(), (tmp_path / f"{run}.md").read_bytes()))
    assert outputs[0] == outputs[1]


def test_docs_show_the_reference_as_the_config_holds_it():
    docs = (REPO / "docs" / "realism.md").read_text()
    reference = yaml.safe_load(REFERENCE.read_text())["reference"]
    for name in realism.STATISTICS:
        assert f"| `{name}` | {comparison.format_value(reference[name])} |" in docs, (
            f"docs/realism.md: {name} differs from {REFERENCE}"
        )


def test_lens_blur_is_chosen_on_other_seeds_and_more_blur_is_less_sharp():
    """The development scenes are the experiment's recipes under other scene seeds, and their
    measured sharpness falls as the blur grows (labelprop.realism.lens_blur)."""
    from conftest import smoke_config
    from labelprop.realism.lens_blur import blur_markdown, blur_table, development_specs

    config = smoke_config()
    config["experiment"]["propagation_sequences"] = config["experiment"]["propagation_sequences"][:1]
    config["experiment"]["propagation_sequences"][0]["frames"] = 6
    reported = {s["seed"] for s in config["experiment"]["propagation_sequences"]}
    assert not reported & {s["seed"] for s in development_specs(config, 1000)}
    rows = blur_table(config, [0.0, 2.0], 1000, workers=1)
    (sharp_blur, sharp, _, _), (soft_blur, soft, _, _) = rows
    assert (sharp_blur, soft_blur) == (0.0, 2.0) and soft < 0.5 * sharp
    assert "| 2 | " in blur_markdown(config, rows, 1000)

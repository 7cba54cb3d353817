"""Synthetic RGB-D scenes: determinism, geometric consistency, sensor model, trajectory."""

from __future__ import annotations

import inspect
import itertools
from pathlib import Path

import numpy as np
import pytest
import yaml

from labelprop.datasets.synthetic.kinect import axial_noise_std
from labelprop.datasets.synthetic.layout import BOXES_CLASS_NAMES, RAW_CLASS_NAMES
from labelprop.datasets.synthetic.render import FrameRenderer, render_sequence
from labelprop.datasets.synthetic.scene import SyntheticScene, build_scene
from labelprop.datasets.synthetic.settings import SyntheticSettings

REALISTIC_CONFIG = Path(__file__).resolve().parents[1] / "config" / "dataset" / "synthetic.yaml"
SMALL = dict(width=160, height=120)
TINY = dict(width=40, height=30)
"""Enough pixels to see which objects are in view; cheap enough for long trajectories."""
TRAJECTORY_FRAMES = 450
"""30 s of trajectory at the default frame step."""
CLEAN = dict(depth_noise=False, edge_dropout=0.0)


def render(scene: SyntheticScene, seed: int, n_frames: int, **settings):
    return list(render_sequence(scene, n_frames, seed, SyntheticSettings(**settings)))


@pytest.fixture(scope="module")
def scene() -> SyntheticScene:
    """The room does not depend on the resolution, so one serves every test."""
    return build_scene(0, SyntheticSettings())


@pytest.fixture(scope="module")
def tiny_sequence(scene):
    return render(scene, 0, TRAJECTORY_FRAMES, **TINY)


def backproject(depth_mm: np.ndarray, pose: np.ndarray, settings: SyntheticSettings):
    """World points of the pixels with depth, and the mask of those pixels."""
    fx, fy, cx, cy = settings.intrinsics()
    v, u = np.nonzero(depth_mm)
    z = depth_mm[v, u] / 1000.0
    camera = np.stack([(u - cx) / fx * z, (v - cy) / fy * z, z], axis=1)
    return camera @ pose[:3, :3].T + pose[:3, 3], depth_mm > 0


def world_rays(pose: np.ndarray, settings: SyntheticSettings) -> np.ndarray:
    fx, fy, cx, cy = settings.intrinsics()
    u, v = np.meshgrid(np.arange(settings.width), np.arange(settings.height))
    rays = np.stack([(u - cx) / fx, (v - cy) / fy, np.ones(u.shape)], axis=-1)
    return rays @ pose[:3, :3].T


# -- settings ------------------------------------------------------------------------------


def test_from_dict_rejects_unknown_key_by_name():
    assert SyntheticSettings.from_dict({"width": 320, "height": 240}).width == 320
    with pytest.raises(ValueError, match="'depth_maxx'"):
        SyntheticSettings.from_dict({"depth_maxx": 3.0})


def test_invalid_settings_are_refused():
    with pytest.raises(ValueError, match="depth_min"):
        SyntheticSettings(depth_min=5.0, depth_max=4.0)


def test_intrinsics_scale_with_resolution():
    assert SyntheticSettings().intrinsics() == (525.0, 525.0, 319.5, 239.5)
    assert SyntheticSettings(**SMALL).intrinsics() == (131.25, 131.25, 79.5, 59.5)


# -- frames --------------------------------------------------------------------------------


def test_default_frame_has_documented_types_and_shapes(scene):
    frames = render_sequence(scene, 1, 3, SyntheticSettings())
    assert inspect.isgenerator(frames)
    frame = next(frames)
    assert frame.color.shape == (480, 640, 3) and frame.color.dtype == np.uint8
    assert frame.depth_mm.shape == (480, 640) and frame.depth_mm.dtype == np.uint16
    assert frame.instances.shape == (480, 640) and frame.instances.dtype == np.uint16
    assert frame.pose.shape == (4, 4) and frame.pose.dtype == np.float64
    assert frame.index == 0 and frame.timestamp == 0.0


def test_frames_carry_rigid_poses_timestamps_and_known_instances(scene):
    settings = SyntheticSettings(**SMALL, frame_step=0.1)
    frames = list(render_sequence(scene, 4, 0, settings))
    for i, frame in enumerate(frames):
        assert frame.index == i and frame.timestamp == pytest.approx(0.1 * i)
        rotation = frame.pose[:3, :3]
        np.testing.assert_allclose(rotation.T @ rotation, np.eye(3), atol=1e-9)
        assert np.linalg.det(rotation) == pytest.approx(1.0)
        np.testing.assert_array_equal(frame.pose[3], [0, 0, 0, 1])
        assert frame.instances.min() >= 1
        assert set(np.unique(frame.instances)) <= set(scene.instance_classes)


def test_same_seed_gives_identical_bytes_and_another_seed_another_scene(scene):
    rebuilt = build_scene(0, SyntheticSettings(**SMALL))
    for a, b in zip(render(scene, 5, 3, **SMALL), render(rebuilt, 5, 3, **SMALL)):
        for name in ("color", "depth_mm", "instances", "pose"):
            assert getattr(a, name).tobytes() == getattr(b, name).tobytes()
    other = build_scene(1, SyntheticSettings(**SMALL))
    assert other.room_size != scene.room_size
    assert render(scene, 6, 1, **SMALL)[0].pose.tobytes() != render(scene, 5, 1, **SMALL)[0].pose.tobytes()


REALISTIC_FRAMES = Path(__file__).resolve().parent / "fixtures" / "realistic_frames_seed0.npz"
"""Three 160x120 frames of seed 0 in the realistic world as the renderer makes them; a change
meant to alter the frames rewrites it. Bytes are the same run to run on one machine, but the
float rounding of numpy's and Embree's vector code differs between CPUs (AVX2, AVX-512), so the
frames are compared with a tolerance a renderer change would exceed."""


def test_speed_ups_leave_the_realistic_frames_identical():
    render_settings = dict(yaml.safe_load(REALISTIC_CONFIG.read_text())["render"])
    settings = SyntheticSettings.from_dict(dict(render_settings, **SMALL))
    frames = list(render_sequence(build_scene(0, settings), 3, 0, settings))
    with np.load(REALISTIC_FRAMES) as reference:
        instances = np.stack([f.instances for f in frames])
        assert np.mean(instances == reference["instances"]) > 0.999
        color = np.stack([f.color for f in frames]).astype(np.int16)
        assert np.mean(np.abs(color - reference["color"]) <= 2) > 0.995
        depth = np.stack([f.depth_mm for f in frames]).astype(np.int32)
        assert np.mean(np.abs(depth - reference["depth_mm"]) <= 2) > 0.995


def test_ray_table_interleaves_origin_and_directions():
    renderer = FrameRenderer(build_scene(0, SyntheticSettings(**TINY)), SyntheticSettings(**TINY))
    origin = np.array([1.0, 2.0, 3.0], np.float32)
    directions = np.random.default_rng(0).normal(size=(3, 40 * 30)).astype(np.float32)
    table = renderer.ray_table(origin, directions)
    assert table.shape == (40 * 30, 6) and table.dtype == np.float32
    np.testing.assert_array_equal(table[:, :3], np.broadcast_to(origin, (40 * 30, 3)))
    np.testing.assert_array_equal(table[:, 3:], directions.T)


# -- scene ---------------------------------------------------------------------------------


@pytest.mark.parametrize("seed", range(3))
def test_scene_holds_most_classes_and_only_known_names(seed):
    classes = set(build_scene(seed, SyntheticSettings()).instance_classes.values())
    assert classes <= set(RAW_CLASS_NAMES)
    assert len(classes) >= len(BOXES_CLASS_NAMES) - 2
    assert {"wall", "floor", "ceiling", "bed", "pillow", "table", "chair", "window", "picture"} <= classes


def test_instance_ids_are_compact_from_one(scene):
    assert sorted(scene.instance_classes) == list(range(1, len(scene.instance_classes) + 1))


def test_objects_do_not_interpenetrate(scene):
    shell = {"wall", "floor", "ceiling"}
    boxes = [(iid, box) for iid, inst in enumerate(scene.layout.instances, 1) for box in inst.boxes]
    lo = np.array([box.lo for _, box in boxes])
    hi = np.array([box.hi for _, box in boxes])
    ids = np.array([iid for iid, _ in boxes])
    in_shell = np.array([scene.instance_classes[iid] in shell for iid in ids])
    overlap = np.clip(np.minimum(hi[:, None], hi[None]) - np.maximum(lo[:, None], lo[None]), 0, None)
    volume = overlap.prod(-1)
    different = (ids[:, None] != ids[None]) & ~(in_shell[:, None] & in_shell[None])
    assert volume[different].max() < 1e-9


def test_instance_at_names_the_nearest_surface(scene):
    lx, ly, h = scene.room_size
    points = np.array([[lx / 2, ly / 2, 0.001], [lx / 2, ly / 2, h - 0.001], [0.001, ly / 2, 0.3 * h]])
    ids = scene.instance_at(points)
    assert ids.dtype == np.uint16
    assert [scene.instance_classes[i] for i in ids] == ["floor", "ceiling", "wall"]


# -- depth ---------------------------------------------------------------------------------


@pytest.mark.parametrize("noise, share", [(False, 0.98), (True, 0.9)])
def test_backprojected_depth_lands_on_the_rendered_instance(scene, noise, share):
    settings = SyntheticSettings(**SMALL, depth_noise=noise)
    for frame in itertools.islice(render_sequence(scene, 60, 1, settings), 0, 60, 20):
        points, has_depth = backproject(frame.depth_mm, frame.pose, settings)
        agree = scene.instance_at(points) == frame.instances[has_depth]
        assert has_depth.mean() > 0.5
        assert agree.mean() > share


def test_depth_noise_grows_with_distance_as_modelled(scene):
    noisy = SyntheticSettings(**SMALL, edge_dropout=0.0)
    clean = SyntheticSettings(**SMALL, **CLEAN)
    errors, depths = [], []
    for a, b in zip(render_sequence(scene, 40, 2, noisy), render_sequence(scene, 40, 2, clean)):
        both = (a.depth_mm > 0) & (b.depth_mm > 0)
        errors.append(a.depth_mm[both].astype(float) - b.depth_mm[both])
        depths.append(b.depth_mm[both] / 1000.0)
    error, z = np.concatenate(errors) / 1000.0, np.concatenate(depths)
    near, far = z < 2.0, z > 3.2
    assert near.sum() > 1000 and far.sum() > 1000
    assert error[far].std() > 3 * error[near].std()
    modelled = z > 1.5
    assert np.std(error[modelled] / axial_noise_std(z[modelled])) == pytest.approx(1.0, abs=0.1)


def test_no_depth_outside_the_range(scene):
    full = SyntheticSettings(**SMALL, **CLEAN, depth_min=0.01, depth_max=20.0, grazing_deg=90.0)
    limited = SyntheticSettings(**SMALL, **CLEAN, depth_min=1.5, depth_max=2.5, grazing_deg=90.0)
    for a, b in zip(render_sequence(scene, 30, 3, full), render_sequence(scene, 30, 3, limited)):
        z = a.depth_mm
        assert z.min() > 0
        assert np.all(b.depth_mm[(z > 2501) | (z < 1499)] == 0)
        inside = (z > 1501) & (z < 2499)
        np.testing.assert_array_equal(b.depth_mm[inside], z[inside])


def test_no_depth_at_grazing_angles(scene):
    settings = SyntheticSettings(**SMALL, **CLEAN, grazing_deg=60.0, depth_max=20.0)
    floor = next(i for i, name in scene.instance_classes.items() if name == "floor")
    for frame in itertools.islice(render_sequence(scene, 30, 4, settings), 0, 30, 10):
        rays = world_rays(frame.pose, settings)
        angle = np.degrees(np.arccos(np.abs(rays[..., 2]) / np.linalg.norm(rays, axis=-1)))
        on_floor = frame.instances == floor
        assert np.all(frame.depth_mm[on_floor & (angle > 60.5)] == 0)
        assert np.all(frame.depth_mm[on_floor & (angle < 59.5)] > 0)
        assert (on_floor & (angle > 60.5)).any()


def test_depth_edges_lose_some_pixels(scene):
    kept = SyntheticSettings(**SMALL, depth_noise=False, edge_dropout=0.0)
    dropped = SyntheticSettings(**SMALL, depth_noise=False, edge_dropout=1.0)
    a, b = next(render_sequence(scene, 1, 5, kept)), next(render_sequence(scene, 1, 5, dropped))
    lost = (a.depth_mm > 0) & (b.depth_mm == 0)
    assert 0 < lost.mean() < 0.05
    np.testing.assert_array_equal(b.depth_mm[b.depth_mm > 0], a.depth_mm[b.depth_mm > 0])


# -- colour --------------------------------------------------------------------------------


def test_colour_noise_has_the_set_strength(scene):
    quiet = SyntheticSettings(**SMALL, color_noise=0.0)
    noisy = SyntheticSettings(**SMALL, color_noise=4.0)
    a, b = next(render_sequence(scene, 1, 6, quiet)), next(render_sequence(scene, 1, 6, noisy))
    unclipped = (a.color > 20) & (a.color < 235)
    difference = b.color.astype(float) - a.color
    assert difference[unclipped].std() == pytest.approx(4.0, rel=0.1)


def test_exposure_drifts_smoothly(scene, tiny_sequence):
    brightness = np.array([f.color.mean() for f in tiny_sequence[:150]])
    fixed = render(scene, 0, 150, **TINY, exposure_drift=0.0, color_noise=0.0)
    gain = brightness / np.array([f.color.mean() for f in fixed])
    assert gain.max() - gain.min() > 0.05
    assert np.abs(np.diff(gain)).max() < 0.02


# -- trajectory ----------------------------------------------------------------------------


def test_trajectory_is_smooth(tiny_sequence):
    poses = np.array([f.pose for f in tiny_sequence])
    step = np.linalg.norm(np.diff(poses[:, :3, 3], axis=0), axis=1)
    relative = np.einsum("nji,njk->nik", poses[:-1, :3, :3], poses[1:, :3, :3])
    turn = np.degrees(np.arccos(np.clip((np.trace(relative, axis1=1, axis2=2) - 1) / 2, -1, 1)))
    assert step.max() < 0.05 and turn.max() < 4.0
    assert 0.005 < step.mean() < 0.03 and 0.3 < turn.mean() < 2.0


def test_trajectory_stays_in_the_free_zone_at_eye_height(scene, tiny_sequence):
    xmin, ymin, xmax, ymax = scene.camera_zone
    positions = np.array([f.pose[:3, 3] for f in tiny_sequence])
    shake = 0.01
    assert np.all((positions[:, 0] > xmin - shake) & (positions[:, 0] < xmax + shake))
    assert np.all((positions[:, 1] > ymin - shake) & (positions[:, 1] < ymax + shake))
    assert np.all((positions[:, 2] > 1.2) & (positions[:, 2] < 1.7))


def test_pillows_leave_the_view_and_come_back(scene, tiny_sequence):
    pillows = [i for i, name in scene.instance_classes.items() if name == "pillow"]
    for pillow in pillows:
        visible = np.array([(f.instances == pillow).any() for f in tiny_sequence])
        first = int(np.argmax(visible))
        gone = first + int(np.argmax(~visible[first:]))
        assert visible[first] and not visible[gone] and visible[gone:].any()


def test_a_render_annotated_later_is_the_store_rendered_annotated(tmp_path):
    """The workflow renders without annotations and annotates in a second job: the store is the
    same file for file, byte for byte, its images linked rather than copied, and an edited
    annotation setting changes the labels only."""
    from conftest import smoke_config
    from labelprop.classes import ClassSet
    from labelprop.datasets.generate import annotate_synthetic_store, write_synthetic_sequence
    from labelprop.io import FrameStore

    config = smoke_config()
    spec = dict(config["experiment"]["propagation_sequences"][0], frames=12, keyframes=3, evaluation_frames=2)
    classes = ClassSet.from_dict(config["classes"]["propagation"])
    write_synthetic_sequence(tmp_path / "whole", spec, config["dataset"], classes, progress=False)
    write_synthetic_sequence(tmp_path / "frames", spec, config["dataset"], classes, progress=False, annotated=False)
    assert FrameStore(tmp_path / "frames").keyframes == [] and not list((tmp_path / "frames" / "labels").iterdir())
    keyframes = annotate_synthetic_store(tmp_path / "frames", tmp_path / "store", spec, config["dataset"], classes)
    assert keyframes == FrameStore(tmp_path / "whole").keyframes and len(keyframes) == 5

    def files(root):
        return {str(p.relative_to(root)): p for p in sorted(root.rglob("*")) if p.is_file()}

    whole, store = files(tmp_path / "whole"), files(tmp_path / "store")
    assert list(whole) == list(store) and all(whole[k].read_bytes() == store[k].read_bytes() for k in whole)
    assert store["color/000001.png"].stat().st_ino == (tmp_path / "frames" / "color" / "000001.png").stat().st_ino
    exact = {**config["dataset"], "annotation": {**config["dataset"]["annotation"], "style": "exact"}}
    annotate_synthetic_store(tmp_path / "frames", tmp_path / "exact", spec, exact, classes)
    changed = {k for k, p in files(tmp_path / "exact").items() if p.read_bytes() != store[k].read_bytes()}
    assert changed and all(k.startswith("labels/") for k in changed)

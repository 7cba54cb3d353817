"""Known answers for each sensor, camera and annotation effect of the realistic renderer."""

from __future__ import annotations

import cv2
import numpy as np
import pytest
from scipy import ndimage

from labelprop.datasets.annotation import annotate, class_borders
from labelprop.datasets.synthetic.camera import (
    blur,
    image_motion_px,
    jpeg_roundtrip,
    motion_blur_kernel,
)
from labelprop.datasets.synthetic.camera_path import camera_rotation
from labelprop.datasets.synthetic.kinect import (
    correlated_noise,
    depth_camera_homography,
    disparity_step_constant,
    into_depth_camera,
    measure_depth,
)
from labelprop.datasets.synthetic.render import FrameRenderer, render_sequence
from labelprop.datasets.synthetic.scene import build_scene
from labelprop.datasets.synthetic.settings import SyntheticSettings

SMALL = dict(width=160, height=120)


def step_depth(shape=(60, 80), near=1.0, far=2.0, column=40) -> np.ndarray:
    z = np.full(shape, far, np.float32)
    z[:, :column] = near
    return z


def quiet(**overrides) -> SyntheticSettings:
    """Settings with every random effect off, so a depth image is exactly predictable."""
    base = dict(depth_noise=False, edge_dropout=0.0, **SMALL)
    base.update(overrides)
    return SyntheticSettings(**base)


def test_misregistration_shifts_depth_edges_by_the_configured_pixels():
    settings = quiet()
    z = step_depth()
    depth = measure_depth(z, np.ones_like(z), np.random.default_rng(0), settings)
    homography = depth_camera_homography(settings.intrinsics(), np.eye(3), np.eye(3), (3.0, 2.0))
    shifted = into_depth_camera(depth, homography)
    assert np.array_equal(shifted[2:, 3:], depth[:-2, :-3])
    # the depth camera sees nothing where the colour camera has no pixels: an invalid border
    assert (shifted[:, :3] == 0).all() and (shifted[:2, :] == 0).all()
    edge_before = np.flatnonzero(np.diff(depth[30].astype(int)))[0]
    edge_after = np.flatnonzero(np.diff(shifted[30].astype(int)))[-1]
    assert edge_after - edge_before == 3


def test_time_offset_is_the_rotation_between_the_two_instants():
    settings = quiet()
    fx = settings.intrinsics()[0]
    yaw = np.radians(1.0)
    rotated = np.array([[np.cos(yaw), 0, np.sin(yaw)], [0, 1, 0], [-np.sin(yaw), 0, np.cos(yaw)]])
    homography = depth_camera_homography(settings.intrinsics(), np.eye(3), rotated, (0.0, 0.0))
    centre = np.array([settings.intrinsics()[2], settings.intrinsics()[3], 1.0])
    seen = homography @ centre
    # the depth camera turned right by 1 degree: its centre pixel looks where colour's x + f tan(1 deg) does
    assert seen[0] / seen[2] - centre[0] == pytest.approx(fx * np.tan(yaw), rel=1e-6)


def looking_at(scene, target: np.ndarray) -> np.ndarray:
    """Camera-to-world pose from the middle of the camera zone at eye height towards `target`."""
    zone = scene.camera_zone
    eye = np.array([(zone[0] + zone[2]) / 2, (zone[1] + zone[3]) / 2, 1.4])
    to = target - eye
    pose = np.eye(4)
    pose[:3, :3] = camera_rotation(np.arctan2(to[1], to[0]), np.arctan2(to[2], np.hypot(to[0], to[1])), 0.0)
    pose[:3, 3] = eye
    return pose


def test_no_depth_materials_return_nothing():
    from labelprop.datasets.synthetic.render import FrameEffects

    settings = SyntheticSettings(no_depth_materials=["window"], **SMALL)
    scene = build_scene(3, settings)
    kinds = np.array([m.kind for m in scene.layout.materials])
    is_window = kinds[scene.triangle_texture] == "window"
    target = scene.vertices[scene.triangles[is_window].ravel()].mean(0)
    window_instances = np.unique(scene.triangle_instance[is_window])
    color, depth, instances = FrameRenderer(scene, settings).render(
        looking_at(scene, target), FrameEffects(), np.random.default_rng(0)
    )
    window = np.isin(instances, window_instances)
    assert window.sum() > 50, "the camera should see the window"
    assert (depth[window] == 0).all()
    plain = SyntheticSettings(**SMALL)
    _, plain_depth, _ = FrameRenderer(scene, plain).render(
        looking_at(scene, target), FrameEffects(), np.random.default_rng(0)
    )
    assert (plain_depth[window] > 0).mean() > 0.5  # without the setting, glass reads like a wall


def test_unknown_material_kind_is_an_error_naming_it():
    settings = SyntheticSettings(no_depth_materials=["unobtainium"], **SMALL)
    scene = build_scene(3, settings)
    with pytest.raises(ValueError, match="unobtainium"):
        FrameRenderer(scene, settings)


def test_dark_surfaces_drop_out_and_bright_ones_do_not():
    settings = quiet(dark_dropout=1.0, dark_albedo=0.3)
    z = np.full((40, 40), 2.0, np.float32)
    luminance = np.zeros_like(z)
    luminance[:, 20:] = 0.9
    depth = measure_depth(z, np.ones_like(z), np.random.default_rng(0), settings, luminance=luminance)
    assert (depth[:, :20] == 0).all() and (depth[:, 20:] > 0).all()


def test_glossy_surfaces_drop_out_only_head_on():
    settings = quiet(specular_materials=["plain"], specular_deg=10.0)
    z = np.full((10, 10), 2.0, np.float32)
    cos_incidence = np.full_like(z, np.cos(np.radians(30.0)))
    cos_incidence[:, :5] = 1.0
    depth = measure_depth(z, cos_incidence, np.random.default_rng(0), settings, glossy=np.ones(z.shape, bool))
    assert (depth[:, :5] == 0).all() and (depth[:, 5:] > 0).all()


def test_quantised_depth_takes_only_kinect_disparity_steps():
    settings = quiet(depth_quantisation=True, width=640, height=480)
    z = np.linspace(1.5, 2.5, 1000, dtype=np.float32).reshape(10, 100)
    depth = measure_depth(z, np.ones_like(z), np.random.default_rng(0), settings).astype(float) / 1000
    c = disparity_step_constant(settings)
    disparity = c / depth
    assert np.abs(disparity - np.rint(disparity)).max() <= c / 1.5**2 * 5e-4 * 1.01  # millimetre rounding only
    steps = np.diff(np.unique(depth))
    # at 2 m the step is 2 m^2 / c = about 11.5 mm (Khoshelham and Elberink: 2.85e-3 z^2)
    assert np.median(steps) == pytest.approx(2.0**2 / c, rel=0.15)


def test_correlated_noise_agrees_between_neighbours():
    rng = np.random.default_rng(0)
    field = correlated_noise(rng, (240, 320), 8.0)
    assert field.std() == pytest.approx(1.0, rel=0.15)
    neighbour_correlation = np.corrcoef(field[:, :-1].ravel(), field[:, 1:].ravel())[0, 1]
    far_correlation = np.corrcoef(field[:, :-40].ravel(), field[:, 40:].ravel())[0, 1]
    assert neighbour_correlation > 0.9 and abs(far_correlation) < 0.1


def test_depth_noise_scale_sets_the_noise_std():
    z = np.full((200, 200), 2.0, np.float32)
    for scale in (0.5, 2.0):
        settings = SyntheticSettings(edge_dropout=0.0, depth_noise_scale=scale, **SMALL)
        depth = measure_depth(z, np.ones_like(z), np.random.default_rng(1), settings).astype(float)
        expected_mm = scale * (0.0012 + 0.0019 * 1.6**2) * 1000
        assert depth.std() == pytest.approx(expected_mm, rel=0.1)


def test_motion_blur_kernel_is_a_normalised_line_of_the_motion_length():
    kernel = motion_blur_kernel(np.array([8.0, 0.0]))
    assert kernel.sum() == pytest.approx(1.0)
    assert kernel.shape[0] == 1  # horizontal motion: one row, cropped to its support
    assert (kernel[0] > 1e-6).sum() in (8, 9)
    diagonal = motion_blur_kernel(np.array([3.0, 3.0]))
    assert diagonal.shape[0] == diagonal.shape[1] and np.allclose(diagonal, diagonal.T, atol=1e-6)
    assert motion_blur_kernel(np.array([0.2, 0.1])) is None


def test_motion_blur_turns_a_step_edge_into_a_ramp_of_the_motion_length():
    image = np.zeros((20, 60, 3), np.float32)
    image[:, 30:] = 200.0
    blurred = blur(image, np.array([10.0, 0.0]))
    row = blurred[10, :, 0]
    ramp = np.flatnonzero((row > 1.0) & (row < 199.0))
    assert len(ramp) in (9, 10, 11)
    assert np.allclose(blurred[:, :, 0], blurred[:, :, 1])
    soft = blur(image, np.zeros(2), lens_blur_px=1.0)[10, :, 0]
    # a Gaussian of std 1 px spreads the step over about +-3 px, symmetric about the edge
    assert 4 <= np.count_nonzero((soft > 1.0) & (soft < 199.0)) <= 7
    assert soft[29] + soft[30] == pytest.approx(200.0, abs=1.0)


def test_image_motion_of_a_turning_camera():
    settings = quiet(width=640, height=480)
    start = np.eye(4)
    end = np.eye(4)
    yaw = np.radians(0.5)
    end[:3, :3] = np.array([[np.cos(yaw), 0, np.sin(yaw)], [0, 1, 0], [-np.sin(yaw), 0, np.cos(yaw)]])
    motion = image_motion_px(settings.intrinsics(), start, end, 2.0)
    # turning right moves the scene left in the image by f tan(yaw)
    assert motion[0] == pytest.approx(-settings.intrinsics()[0] * np.tan(yaw), rel=1e-6)
    assert motion[1] == pytest.approx(0.0, abs=1e-9)


def test_jpeg_roundtrip_matches_the_reversed_view_reference():
    """The channel swaps by cvtColor give the bytes of the earlier numpy-view version."""
    image = np.random.default_rng(3).integers(0, 256, (48, 64, 3), dtype=np.uint8)
    ok, encoded = cv2.imencode(".jpg", image[..., ::-1], [cv2.IMWRITE_JPEG_QUALITY, 85])
    assert ok
    np.testing.assert_array_equal(jpeg_roundtrip(image, 85), cv2.imdecode(encoded, cv2.IMREAD_COLOR)[..., ::-1])


def test_jpeg_roundtrip_loses_little_and_is_deterministic():
    rng = np.random.default_rng(0)
    image = np.clip(ndimage.gaussian_filter(rng.uniform(0, 255, (64, 64, 3)), (3, 3, 0)) * 2 - 128, 0, 255).astype(
        np.uint8
    )
    once = jpeg_roundtrip(image, 85)
    assert not np.array_equal(once, image)
    assert np.array_equal(once, jpeg_roundtrip(image, 85))
    mse = ((once.astype(float) - image) ** 2).mean()
    assert 10 * np.log10(255**2 / mse) > 30
    assert jpeg_roundtrip(image, 0) is image


def test_white_balance_drift_changes_channels_apart():
    settings = SyntheticSettings(white_balance_drift=0.2, color_noise=0.0, exposure_drift=0.0, **SMALL)
    clean = SyntheticSettings(color_noise=0.0, exposure_drift=0.0, **SMALL)
    scene = build_scene(3, settings)
    drifted = [f.color.astype(float) for f in render_sequence(scene, 1, 3, settings)][0]
    plain = [f.color.astype(float) for f in render_sequence(scene, 1, 3, clean)][0]
    bright = plain.sum(-1) > 150
    ratios = drifted[bright].mean(0) / plain[bright].mean(0)
    assert np.ptp(ratios) > 0.01 and np.all(np.abs(ratios - 1) <= 0.2 + 0.02)


def label_map() -> np.ndarray:
    gt = np.full((120, 160), 9, np.uint8)  # wall
    gt[80:] = 4  # floor
    gt[30:70, 20:70] = 7  # picture
    gt[90:100, 100:108] = 6  # a small object
    return gt


def test_polygons_cover_the_label_map_within_the_tolerance():
    gt = label_map()
    names = [f"c{i}" for i in range(11)]
    config = {"style": "polygons", "tolerance_px": 2.0, "min_area_px": 10, "boundary_px": 0}
    labels = annotate(gt, config, names, np.random.default_rng(0))
    wrong = labels != gt
    near_border = ndimage.binary_dilation(class_borders(gt), iterations=int(np.ceil(2.0)) + 1)
    assert not (wrong & ~near_border).any()
    assert wrong.mean() < 0.02


def test_annotation_leaves_an_unlabelled_band_and_skips_small_objects():
    gt = label_map()
    names = [f"c{i}" for i in range(11)]
    banded = annotate(gt, {"style": "exact", "boundary_px": 2}, names, np.random.default_rng(0))
    band = banded == 0
    assert band[75:85, 40].sum() == 4  # 2 pixels either side of the wall/floor border
    assert (banded[~band] == gt[~band]).all()
    skipped = annotate(
        gt, {"style": "exact", "skip_small": 1.0, "small_object_px": 200}, names, np.random.default_rng(0)
    )
    assert (skipped[90:100, 100:108] == 0).all() and (skipped[gt == 9] == 9).all()
    with pytest.raises(ValueError, match="scribbles"):
        annotate(gt, {"style": "scribbles"}, names, np.random.default_rng(0))


def test_projector_shadow_is_as_wide_as_the_disparity_jump_left_of_a_near_object():
    settings = quiet(projector_shadow=True, width=640, height=480)
    z = np.full((4, 400), 2.0, np.float32)
    z[:, 200:300] = 1.0
    depth = measure_depth(z, np.ones_like(z), np.random.default_rng(0), settings)
    missing = np.flatnonzero(depth[0] == 0)
    expected = 580.0 * 0.075 * (1 / 1.0 - 1 / 2.0)  # f b (1/z_near - 1/z_far) = 21.75 px
    assert missing.max() == 199 and len(missing) == pytest.approx(expected, abs=1.0)
    assert (depth[:, 200:300] > 0).all() and (depth[:, 300:] > 0).all()


def test_right_border_columns_never_have_depth():
    settings = quiet(depth_invalid_columns=8, width=640, height=480)
    z = np.full((10, 50), 2.0, np.float32)
    depth = measure_depth(z, np.ones_like(z), np.random.default_rng(0), settings)
    assert (depth[:, -8:] == 0).all() and (depth[:, :-8] > 0).all()
    smaller = measure_depth(z, np.ones_like(z), np.random.default_rng(0), quiet(depth_invalid_columns=8))
    assert (smaller[:, -2:] == 0).all() and (smaller[:, :-2] > 0).all()  # 8 px at 640 wide are 2 at 160

"""Camera poses: rigid estimation, ICP, feature odometry on known motions, chaining, bad input, errors."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from labelprop.config.compose import ConfigError, compose_config
from labelprop.config.poses import OdometryConfig, PosesConfig
from labelprop.config.structured import structured, with_values
from labelprop.errors import InputError
from labelprop.geometry import Intrinsics, invert_rigid, transform_points
from labelprop.poses.chain import anchor_trajectory, chain_trajectory, make_frame
from labelprop.poses.estimate import estimate_frames
from labelprop.poses.icp import icp, icp_image, icp_size
from labelprop.poses.rigid import kabsch, ransac_rigid
from labelprop.poses.trajectory_error import trajectory_error

INTR = Intrinsics(320, 240, 290.0, 290.0, 159.5, 119.5)


def cfg(**changes) -> OdometryConfig:
    """The schema's odometry settings with `changes` (nested keys joined by __, e.g. icp__scale)."""
    return with_values(OdometryConfig, {key.replace("__", "."): value for key, value in changes.items()}, "odometry")


def motion(rot_deg=(1.0, -2.0, 1.5), t=(0.02, -0.01, 0.015)) -> np.ndarray:
    m = np.eye(4)
    m[:3, :3] = Rotation.from_euler("xyz", rot_deg, degrees=True).as_matrix()
    m[:3, 3] = t
    return m


def assert_close_motion(a, b, trans_m, rot_deg):
    delta = invert_rigid(a) @ b
    angle = np.degrees(np.arccos(np.clip((np.trace(delta[:3, :3]) - 1) / 2, -1, 1)))
    assert np.linalg.norm(delta[:3, 3]) < trans_m and angle < rot_deg, (delta, angle)


# --- a textured room corner and exact views of it -------------------------------------------
def room_view(pose: np.ndarray, intr: Intrinsics = INTR):
    """Colour and depth of a textured box room (walls 1-3.5 m away) seen from camera-to-world `pose`."""
    import cv2

    rng = np.random.default_rng(7)
    texture = cv2.GaussianBlur(rng.integers(0, 255, size=(256, 256, 3)).astype(np.float32), (0, 0), 1.5)
    texture = (texture - texture.mean()) * 3 + 128
    u, v = np.meshgrid(np.arange(intr.width), np.arange(intr.height))
    rays = np.stack([(u - intr.cx) / intr.fx, (v - intr.cy) / intr.fy, np.ones_like(u, float)], axis=-1)
    d_world = rays @ pose[:3, :3].T
    origin = pose[:3, 3]
    best_t = np.full(u.shape, np.inf)
    coords = np.zeros(u.shape + (2,))
    # planes: x = +-1.2, y = +-1.0, z = 3.5 (back wall)
    for axis, offset, (a, b) in (
        (0, 1.2, (1, 2)),
        (0, -1.2, (1, 2)),
        (1, 1.0, (0, 2)),
        (1, -1.0, (0, 2)),
        (2, 3.5, (0, 1)),
    ):
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (offset - origin[axis]) / d_world[..., axis]
        hit = (t > 0) & (t < best_t)
        p = origin + t[..., None] * d_world
        best_t = np.where(hit, t, best_t)
        coords[hit] = np.stack([p[..., a], p[..., b]], axis=-1)[hit] + axis * 3.7 + offset
    z = best_t  # ray z-component is 1 in the camera frame, so t is depth
    # texture looked up bilinearly in world units (40 texels a metre): consistent across views
    maps = (np.mod(coords * 40, 256)).astype(np.float32)
    tex = cv2.remap(texture, maps[..., 1], maps[..., 0], cv2.INTER_LINEAR, borderMode=cv2.BORDER_WRAP)
    color = tex.clip(0, 255).astype(np.uint8)
    return color, z.astype(np.float32)


def room_frames(poses):
    return [(f"{i:03d}", *room_view(p)) for i, p in enumerate(poses)]


# --- rigid estimation -------------------------------------------------------------------------
def test_kabsch_recovers_exact_motion():
    rng = np.random.default_rng(0)
    src = rng.normal(size=(50, 3))
    truth = motion((20, -35, 60), (0.5, -1.0, 2.0))
    dst = transform_points(truth, src)
    np.testing.assert_allclose(kabsch(src, dst), truth, atol=1e-10)
    planar = src.copy()
    planar[:, 2] = 0  # coplanar points: the determinant fix must still give a rotation
    estimate = kabsch(planar, transform_points(truth, planar))
    np.testing.assert_allclose(estimate, truth, atol=1e-10)
    with pytest.raises(ValueError):
        kabsch(src[:2], dst[:2])


def test_ransac_with_30_percent_outliers():
    rng = np.random.default_rng(1)
    src = rng.uniform(-1, 1, size=(200, 3)) + [0, 0, 2]
    truth = motion()
    dst = transform_points(truth, src) + rng.normal(scale=0.002, size=src.shape)
    outliers = rng.choice(200, 60, replace=False)
    dst[outliers] += rng.uniform(0.1, 0.5, size=(60, 3)) * rng.choice([-1, 1], size=(60, 3))
    fit = ransac_rigid(src, dst, threshold=0.01, iterations=200, rng=np.random.default_rng(0))
    expected = np.ones(200, bool)
    expected[outliers] = False
    assert np.array_equal(fit.inliers, expected)
    assert_close_motion(fit.transform, truth, 1e-3, 0.05)
    plain = kabsch(src, dst)  # without RANSAC the outliers pull the fit off
    assert np.linalg.norm(plain[:3, 3] - truth[:3, 3]) > 0.01
    assert ransac_rigid(src[:2], dst[:2], 0.01) is None


def test_icp_recovers_motion_from_identity():
    truth = motion((0.5, 1.0, -0.5), (0.02, 0.01, -0.015))
    color0, depth0 = room_view(np.eye(4))
    color1, depth1 = room_view(invert_rigid(truth))  # camera 1 sees camera-0 points at truth @ p
    config = cfg().icp
    size = icp_size(INTR, 0.5)
    images = icp_image(depth0, color0, size), icp_image(depth1, color1, size)
    result = icp(*images, INTR.scaled(*size), np.eye(4), config)
    assert result.fitness > 0.8
    assert_close_motion(result.transform, truth, 0.003, 0.2)
    colored = icp(*images, INTR.scaled(*size), np.eye(4), dataclasses.replace(config, method="colored"))
    assert_close_motion(colored.transform, truth, 0.015, 0.5)  # the photometric term converges less far from identity
    flat = np.full_like(depth0, 2.0)  # a wall facing the camera leaves sliding along it unconstrained
    lost = icp(icp_image(flat, color0, size), icp_image(flat, color1, size), INTR.scaled(*size), np.eye(4), config)
    assert np.isfinite(lost.transform).all()
    with pytest.raises(ValueError, match="odometry.icp.method"):
        icp(*images, INTR.scaled(*size), np.eye(4), dataclasses.replace(config, method="gicp"))


# --- odometry on known motions ----------------------------------------------------------------
def circle_poses(n, step_m=0.01, step_deg=0.6):
    poses, pose = [], np.eye(4)
    step = motion((0.2, step_deg, 0.1), (step_m, 0.002, 0.004))
    for _ in range(n):
        poses.append(pose)
        pose = pose @ step
    return poses


@pytest.mark.parametrize("descriptor", ["sift", "orb"])
def test_feature_odometry_recovers_known_motion(descriptor):
    gt = circle_poses(6)
    config = cfg(features__descriptor=descriptor, features__descriptor_scale=1.0)
    poses, statuses = estimate_frames(room_frames(gt), INTR, "odometry", config)
    assert [s.status for s in statuses] == ["anchor"] + ["tracked"] * 5
    assert all(s.inliers >= 25 for s in statuses[1:])
    for estimate, truth in zip(poses, gt):
        assert_close_motion(estimate, truth, 0.003, 0.15)


def test_keypoints_on_every_frame_join_the_tracked_corners():
    gt = circle_poses(4)
    runs = {
        use: estimate_frames(
            room_frames(gt), INTR, "odometry", cfg(features__keypoints=use, features__descriptor_scale=1.0)
        )
        for use in ("fallback", "always")
    }
    fallback, always = (runs[u][1][1:] for u in ("fallback", "always"))
    # the tracked corners suffice here, so only `always` adds descriptor matches
    assert all(a.correspondences > f.correspondences for a, f in zip(always, fallback))
    for estimate, truth in zip(runs["always"][0], gt):
        assert_close_motion(estimate, truth, 0.003, 0.15)
    with pytest.raises(ValueError, match="odometry.features.keypoints"):
        estimate_frames(room_frames(gt), INTR, "odometry", cfg(features__keypoints="sometimes"))


def test_icp_fallback_when_ransac_has_too_few_inliers():
    gt = circle_poses(3)
    config = cfg(ransac__min_inliers=10**6)  # no feature fit is ever accepted
    poses, statuses = estimate_frames(room_frames(gt), INTR, "odometry", config)
    assert [s.status for s in statuses] == ["anchor", "icp", "icp"]
    assert all(s.icp_fitness > 0.5 for s in statuses[1:])
    for estimate, truth in zip(poses, gt):
        assert_close_motion(estimate, truth, 0.005, 0.3)


# --- chaining and the bad-input rule ----------------------------------------------------------
class ScriptedEstimator:
    """Returns given poses (None = failure), to check the chaining and flagging logic alone."""

    def __init__(self, answers):
        self.answers, self.has_reference, self.commits = answers, False, []

    def estimate(self, frame, guess, status):
        return self.answers[int(frame.frame_id)]

    def commit(self, frame, pose, reset, status):
        self.has_reference = True
        self.commits.append((frame.frame_id, reset))


def flat_frame(i, depth=1.0, shade=None):
    color = np.full((24, 32, 3), (i * 37) % 200 + 20 if shade is None else shade, np.uint8)
    return make_frame(f"{i}", color, np.full((24, 32), depth, np.float32), 0.3, 4.0)


def test_chain_composes_anchors_and_guesses_constant_velocity():
    step = motion((0, 2, 0), (0.01, 0, 0))
    truth = [np.linalg.matrix_power(step, i) for i in range(6)]
    answers = [None, truth[1], truth[2], None, truth[4], truth[5] @ motion((0, 0, 0), (1.0, 0, 0))]
    frames = [flat_frame(i) for i in range(6)]
    poses, statuses = chain_trajectory(frames, ScriptedEstimator(answers), cfg())
    np.testing.assert_allclose(poses[:3], truth[:3], atol=1e-12)
    np.testing.assert_allclose(poses[3], truth[3], atol=1e-12)  # lost: previous motion applied again
    assert (statuses[3].status, statuses[3].flag) == ("guessed", "tracking_lost")
    # frame 5 jumps by a metre: implausible at sensor rate, so it is guessed and flagged too
    assert statuses[5].flag == "tracking_lost"
    np.testing.assert_allclose(poses[5], truth[5], atol=1e-12)
    anchor = motion((10, 20, 30), (1, 2, 3))
    np.testing.assert_allclose(anchor_trajectory(poses, anchor)[4], anchor @ truth[4], atol=1e-12)


def test_bad_frames_are_flagged_never_silent_identity(caplog):
    step = motion((0, 1, 0), (0.01, 0, 0))
    truth = [np.linalg.matrix_power(step, i) for i in range(5)]
    frames = [flat_frame(0), flat_frame(1), flat_frame(2, depth=0.0), flat_frame(3), flat_frame(3)]
    frames[4].frame_id = "4"
    estimator = ScriptedEstimator(truth)
    with caplog.at_level("WARNING", logger="labelprop.poses"):
        poses, statuses = chain_trajectory(frames, estimator, cfg())
    assert [s.flag for s in statuses] == ["", "", "insufficient_depth", "", "identical_frame"]
    np.testing.assert_allclose(poses[2], truth[2], atol=1e-12)  # constant velocity, not identity
    np.testing.assert_allclose(poses[4], poses[3] @ step, atol=1e-12)
    assert "frame 2: insufficient depth" in caplog.text and "frame 4: identical frame" in caplog.text
    assert ("2", False) not in estimator.commits  # a depthless frame never becomes a reference


def test_feature_odometry_flags_frames_it_cannot_track():
    gt = circle_poses(3)
    frames = room_frames(gt)
    blank = (np.zeros_like(frames[1][1]), np.zeros_like(frames[1][2]))
    frames.insert(2, ("blank", *blank))  # no depth at all
    frames[3] = (frames[3][0], frames[3][1], frames[3][2] + 3.0)  # depth pushed out of range -> missing
    poses, statuses = estimate_frames(frames, INTR, "odometry", cfg())
    assert [s.flag for s in statuses] == ["", "", "insufficient_depth", "insufficient_depth"]
    assert np.all(np.isfinite(poses)) and not np.allclose(poses[2], np.eye(4))


# --- trajectory error -------------------------------------------------------------------------
def test_ate_and_rpe_on_known_perturbed_trajectory():
    gt = np.stack(circle_poses(20, step_m=0.05, step_deg=5))
    stamps = np.arange(20) / 30.0
    moved = anchor_trajectory(gt, motion((30, 10, -20), (1, 2, 3)))  # a rigid motion of the whole path
    err = trajectory_error(stamps, moved, gt)
    assert err["ate_rmse_m"] < 1e-9 and err["rpe_trans_rmse_m"] < 1e-9 and err["rpe_rot_rmse_deg"] < 1e-6
    bumped = gt.copy()
    bumped[10, :3, 3] += [0.0, 0.0, 0.04]  # one pose 4 cm off
    err = trajectory_error(stamps, bumped, gt)
    rpe = np.asarray(err["rpe_trans_m"])
    np.testing.assert_allclose(rpe[[9, 10]], 0.04, atol=1e-9)
    assert np.abs(np.delete(rpe, [9, 10])).max() < 1e-9
    assert 0.04 / np.sqrt(20) * 0.9 < err["ate_rmse_m"] < 0.04
    assert err["path_length_m"] == pytest.approx(np.linalg.norm(np.diff(gt[:, :3, 3], axis=0), axis=1).sum())
    with pytest.raises(InputError, match="differ in length"):
        trajectory_error(stamps[:5], gt[:5], gt[:6])


# --- config -------------------------------------------------------------------------------------
def test_odometry_group_yaml_mirrors_schema_defaults():
    composed = compose_config(["experiment=smoke"])
    assert composed["odometry"] == dataclasses.asdict(OdometryConfig())
    assert composed["poses"] == dataclasses.asdict(PosesConfig())
    with pytest.raises(dataclasses.FrozenInstanceError):
        cfg().icp.scale = 1.0


def test_config_switches_method_for_every_stage():
    assert compose_config(["experiment=smoke"])["poses"]["method"] == "gt"
    assert compose_config(["experiment=smoke", "poses=odometry"])["poses"]["method"] == "odometry"
    config = compose_config(["experiment=smoke", "poses=rgbd_odometry", "odometry.features.descriptor=orb"])
    assert config["poses"]["method"] == "rgbd_odometry" and config["odometry"]["features"]["descriptor"] == "orb"
    assert structured(OdometryConfig, config["odometry"], "odometry").features.descriptor == "orb"
    with pytest.raises(ConfigError, match="poses.features"):  # the estimation knobs left the poses group
        compose_config(["experiment=smoke", "poses.features.descriptor=orb"])
    with pytest.raises(ValueError, match="odometry.features.descriptor"):
        estimate_frames(room_frames(circle_poses(2)), INTR, "odometry", cfg(features__descriptor="surf"))
    with pytest.raises(ValueError, match="method"):
        estimate_frames([], INTR, "slam", cfg())

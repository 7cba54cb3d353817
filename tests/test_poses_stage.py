"""The poses stage on frame stores: both methods, output files, error table, plot, real 7-Scenes frames."""

from __future__ import annotations

import dataclasses
import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest

from labelprop.config.poses import OdometryConfig
from labelprop.errors import InputError
from labelprop.io import read_tum_poses, write_tum_poses
from labelprop.poses.error_table import poses_table, sequence_errors, write_errors
from labelprop.poses.estimate import estimate_frames, estimate_store, write_result
from labelprop.poses.trajectory_error import trajectory_error

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def estimated(synthetic_store, tmp_path_factory):
    out = tmp_path_factory.mktemp("poses")
    files = {}
    for method in ("odometry", "rgbd_odometry"):
        result = estimate_store(synthetic_store, method, OdometryConfig())
        files[method] = (out / f"{method}.txt", out / f"{method}.json")
        write_result(result, *files[method])
    return out, files


def test_both_methods_track_the_synthetic_store(synthetic_store, estimated):
    _, files = estimated
    gt = synthetic_store.poses_gt()
    gt = np.stack([gt[f] for f in synthetic_store.frame_ids])
    for method, (poses_path, status_path) in files.items():
        stamps, poses = read_tum_poses(poses_path)
        np.testing.assert_allclose(stamps, synthetic_store.meta.timestamps, atol=1e-6)
        np.testing.assert_allclose(poses[0], gt[0], atol=1e-6)  # anchored at the first gt pose
        status = json.loads(status_path.read_text())
        assert status["anchor"] == "gt_first" and len(status["frames_status"]) == len(gt)
        assert status["counts"].get("tracking_lost", 0) == 0, status
        err = trajectory_error(stamps, poses, gt)
        # 160x120, 10 frames of the realistic sensor (misregistered, quantised depth): a few
        # millimetres; an identity trajectory would be off by about the path itself
        assert err["ate_rmse_m"] < 0.2 * err["path_length_m"], (method, err["ate_rmse_m"], err["path_length_m"])


def test_identity_anchor_without_ground_truth(synthetic_store):
    config = OdometryConfig(anchor="identity")
    frames = [(f, synthetic_store.color(f), synthetic_store.depth_m(f)) for f in synthetic_store.frame_ids[:3]]
    poses, _ = estimate_frames(frames, synthetic_store.intrinsics, "odometry", config)
    np.testing.assert_allclose(poses[0], np.eye(4))
    with pytest.raises(ValueError, match="odometry.anchor"):
        estimate_store(synthetic_store, "odometry", dataclasses.replace(config, anchor="origin"))


def test_error_json_and_table(synthetic_store, estimated, tmp_path):
    _, files = estimated
    errors, trajectories = sequence_errors(
        synthetic_store, {m: p for m, (p, _) in files.items()}, {m: s for m, (_, s) in files.items()}
    )
    assert set(trajectories) == {"gt", "odometry", "rgbd_odometry"}
    write_errors(errors, tmp_path / "error.json")
    frame = poses_table(
        [synthetic_store.name], [tmp_path / "error.json"], tmp_path / "poses.csv", tmp_path / "poses.md"
    )
    assert list(frame["method"]) == ["odometry", "rgbd_odometry", "odometry", "rgbd_odometry"]
    assert frame["ate_rmse_m"].notna().all()
    assert "ATE" in (tmp_path / "poses.md").read_text()


def test_pose_file_of_wrong_length_is_an_input_error(synthetic_store, estimated, tmp_path):
    _, files = estimated
    stamps, poses = read_tum_poses(files["odometry"][0])
    write_tum_poses(tmp_path / "short.txt", stamps[:-2], poses[:-2])
    with pytest.raises(InputError, match="re-run the poses stage"):
        sequence_errors(synthetic_store, {"odometry": tmp_path / "short.txt"}, {"odometry": files["odometry"][1]})


def test_short_run_on_real_7scenes_frames(redkitchen):
    spec = importlib.util.spec_from_file_location("bench_poses", REPO / "benchmarks" / "bench_poses.py")
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    intr, ids, stamps, gt, frames = bench.load_sevenscenes(redkitchen, limit=30)
    poses, statuses = estimate_frames(frames(), intr, "odometry", OdometryConfig(), gt[0])
    assert all(s.status in ("anchor", "tracked") or s.flag == "identical_frame" for s in statuses)
    err = trajectory_error(stamps, poses, gt)
    # 30 frames, about 0.2 m of hand-held motion: a few millimetres against KinectFusion
    assert err["ate_rmse_m"] < 0.01, err["ate_rmse_m"]
    assert err["rpe_rot_rmse_deg"] < 0.5


def test_table_ii_states_the_error_of_the_poses_it_propagated_from(tmp_path):
    """The odometry's ATE over the sequences, as Table II's notes print it; nothing for exact
    poses or where a sequence has no ground truth to measure against."""
    from labelprop.poses.error_table import trajectory_error_note

    files = []
    for name, rmse, share in (("a", 0.004, 0.5), ("b", 0.010, 0.8), ("c", 0.020, 2.0)):
        write_errors({"odometry": {"ate_rmse_m": rmse, "ate_percent_of_path": share}}, tmp_path / f"{name}.json")
        files.append(tmp_path / f"{name}.json")
    note = trajectory_error_note("odometry", files)
    assert note == (
        "Their error against the ground-truth trajectory (tables/poses.md): ATE RMSE median 1.00 cm "
        "(0.40 to 2.00 cm over 3 sequences), median 0.80 % of the path length."
    )
    assert trajectory_error_note("gt", files) is None and trajectory_error_note("odometry", []) is None
    write_errors({"odometry": {"guessed_frames": 0}}, tmp_path / "no_gt.json")
    assert trajectory_error_note("odometry", [*files, tmp_path / "no_gt.json"]) is None

"""The frames paper 2 maps: motion keyframes, the estimated gravity frame, the frame subset store."""

from __future__ import annotations

from dataclasses import replace

import cv2
import numpy as np
import pytest

from labelprop.config.mapping import MappingFeaturesConfig, MappingFramesConfig
from labelprop.evaluation.mapping_frames import frames_table
from labelprop.io import FrameStore
from labelprop.mapping.frames import (
    gravity_frame,
    mapped_frames,
    motion_keyframes,
    rotation_deg,
    scaled_step,
    write_frame_subset,
)

FEATURES = MappingFeaturesConfig(min_depth_m=0.1, max_depth_m=10.0, floor_percentile=1.0)
NORMAL_STEP = scaled_step(10, 160)  # the 160x120 store


def pose(x: float = 0.0, yaw_deg: float = 0.0) -> np.ndarray:
    p = np.eye(4)
    p[:3, :3] = cv2.Rodrigues(np.array([0.0, np.radians(yaw_deg), 0.0]))[0]
    p[0, 3] = x
    return p


def test_motion_keyframes_by_hand():
    walking = [pose(x=0.03 * k) for k in range(13)]  # 3 cm per frame: 12 cm at every 4th
    assert motion_keyframes(walking, 0.10, 10.0) == [0, 4, 8, 12]
    turning = [pose(yaw_deg=3.0 * k) for k in range(9)]  # 3 degrees per frame
    assert motion_keyframes(turning, 0.10, 10.0) == [0, 4, 8]
    # a forced frame is kept and the distance counts from it
    assert motion_keyframes(walking, 0.10, 10.0, forced={2}) == [0, 2, 6, 10]
    assert rotation_deg(pose(yaw_deg=0), pose(yaw_deg=30)) == pytest.approx(30.0)


def tilted(poses: dict, degrees: float) -> dict:
    """The same trajectory in a world turned about x: its z is no longer up."""
    turn = np.eye(4)
    turn[:3, :3] = cv2.Rodrigues(np.array([np.radians(degrees), 0.0, 0.0]))[0]
    return {f: turn @ p for f, p in poses.items()}


def test_gravity_frame_recovers_up_and_floor_from_a_tilted_trajectory(synthetic_store):
    """The synthetic world is z up, floor at 0: a trajectory given in a world tilted by 25
    degrees and moved comes back with the first camera's true height and up."""
    store = synthetic_store
    poses = tilted(store.poses_gt(), 25.0)
    for p in poses.values():
        p[:3, 3] += [3.0, -1.0, 2.0]
    aligned, report = gravity_frame(store, store.frame_ids, store.frame_ids, poses, FEATURES, NORMAL_STEP)
    assert report["up_error_deg"] < 2.0
    assert abs(report["height_error_m"]) < 0.05
    truth = store.poses_gt()[store.frame_ids[0]]
    assert aligned[store.frame_ids[0]][2, 3] == pytest.approx(truth[2, 3], abs=0.05)
    # relative motion is kept: the gravity frame is one rigid transform of the input
    a, b = store.frame_ids[0], store.frame_ids[-1]
    np.testing.assert_allclose(np.linalg.inv(aligned[a]) @ aligned[b], np.linalg.inv(poses[a]) @ poses[b], atol=1e-9)


def test_frame_subset_is_a_store_of_just_those_frames(synthetic_store, tmp_path):
    store = synthetic_store
    kept = [store.frame_ids[0], store.keyframes[1], store.frame_ids[-1]]
    write_frame_subset(store, kept, tmp_path / "subset")
    subset = FrameStore(tmp_path / "subset")
    subset.validate()
    assert subset.frame_ids == kept and set(subset.keyframes) <= set(kept) and store.keyframes[1] in subset.keyframes
    np.testing.assert_array_equal(subset.color(kept[1]), store.color(kept[1]))
    np.testing.assert_array_equal(subset.poses_gt()[kept[2]], store.poses_gt()[kept[2]])
    assert subset.timestamp(kept[2]) == store.timestamp(kept[2])


def test_mapped_frames_keeps_the_annotated_keyframes_and_rejects_unknown_settings(synthetic_store):
    store = synthetic_store
    poses = store.poses_gt()
    settings = MappingFramesConfig(selection="motion", min_translation_m=100.0, min_rotation_deg=180.0)
    kept, motion = mapped_frames(store, poses, settings)
    assert kept == sorted(set([store.frame_ids[0], *store.keyframes]), key=store.frame_ids.index)
    assert motion["mean_translation_m"] > 0
    everything, _ = mapped_frames(store, poses, replace(settings, selection="all"))
    assert everything == store.frame_ids
    with pytest.raises(ValueError, match="selection"):
        mapped_frames(store, poses, replace(settings, selection="every_other"))


def test_frames_table_has_a_mean_row():
    reports = [
        {
            "sequence": s,
            "selection": "motion",
            "gravity": "estimate",
            "frames": 150,
            "mapped": m,
            "mean_translation_m": 0.1,
            "mean_rotation_deg": 5.0,
            "up_error_deg": e,
            "height_error_m": 0.02,
        }
        for s, m, e in (("a", 30, 1.0), ("b", 40, 3.0))
    ]
    table = frames_table(reports).set_index("scene")
    assert table.loc["mean", "mapped"] == 35 and table.loc["mean", "up_error_deg"] == 2.0
    assert table.loc["a", "height_error_cm"] == pytest.approx(2.0)

"""Frame store and file formats: round trips and every validation error."""

import json

import numpy as np
import pytest

from labelprop.errors import InputError
from labelprop.geometry import Intrinsics
from labelprop.io import (
    FrameStore,
    FrameStoreWriter,
    SequenceMeta,
    read_color,
    read_label,
    read_tum_poses,
    read_uint16,
    write_color,
    write_label,
    write_tum_poses,
    write_uint16,
)
from labelprop.io.atomic import atomic_directory

W, H = 16, 12


def make_meta(**changes):
    meta = dict(
        name="seq",
        dataset="test",
        intrinsics=Intrinsics(W, H, 20.0, 20.0, 7.5, 5.5),
        class_set="paper1",
        keyframes=["000000", "000002"],
    )
    meta.update(changes)
    return SequenceMeta(**meta)


def random_frame(rng):
    color = rng.integers(0, 256, size=(H, W, 3), dtype=np.uint8)
    depth = rng.integers(0, 5000, size=(H, W), dtype=np.uint16)
    labels = rng.integers(0, 11, size=(H, W), dtype=np.uint8)
    return color, depth, labels


def pose_at(i):
    pose = np.eye(4)
    angle = 0.1 * i
    pose[:3, :3] = [[np.cos(angle), -np.sin(angle), 0], [np.sin(angle), np.cos(angle), 0], [0, 0, 1]]
    pose[:3, 3] = [0.1 * i, 0.0, 1.0]
    return pose


def write_store(path, n=3, **meta_changes):
    rng = np.random.default_rng(0)
    frames = [random_frame(rng) for _ in range(n)]
    with FrameStoreWriter(path, make_meta(**meta_changes), palette=[(i, i, i) for i in range(11)]) as writer:
        for i, (color, depth, labels) in enumerate(frames):
            fid = f"{i:06d}"
            writer.add_frame(
                fid,
                0.5 * i,
                color,
                depth,
                gt=labels,
                instances=depth,
                label=labels if fid in writer.meta.keyframes else None,
                pose=pose_at(i),
            )
    return frames


def test_frame_store_round_trip(tmp_path):
    frames = write_store(tmp_path / "seq")
    store = FrameStore(tmp_path / "seq")
    store.validate()
    assert store.frame_ids == ["000000", "000001", "000002"]
    assert store.meta.has_gt and store.meta.has_instances and store.meta.has_poses
    for i, (color, depth, labels) in enumerate(frames):
        fid = f"{i:06d}"
        np.testing.assert_array_equal(store.color(fid), color)
        np.testing.assert_array_equal(store.depth_mm(fid), depth)
        np.testing.assert_allclose(store.depth_m(fid), depth / 1000.0, rtol=1e-6)
        np.testing.assert_array_equal(store.gt(fid), labels)
        np.testing.assert_allclose(store.poses_gt()[fid], pose_at(i), atol=1e-8)
    np.testing.assert_array_equal(store.label("000002"), frames[2][2])
    assert store.timestamp("000001") == 0.5


def test_sequence_json_is_unchanged_by_reading_and_writing_again(tmp_path):
    """The camera is stored as flat keys after name and dataset, whatever SequenceMeta holds it
    as: a store read and written again is the same file, byte for byte."""
    write_store(tmp_path / "first")
    written = (tmp_path / "first" / "sequence.json").read_text()
    keys = list(json.loads(written))
    assert keys[:9] == ["name", "dataset", "width", "height", "fx", "fy", "cx", "cy", "class_set"]
    store = FrameStore(tmp_path / "first")
    assert store.intrinsics == Intrinsics(W, H, 20.0, 20.0, 7.5, 5.5) and store.size == (W, H)
    frame_ids, keyframes = list(store.frame_ids), set(store.keyframes)
    stamps, poses = [store.timestamp(f) for f in frame_ids], store.poses_gt()
    frames = [(store.color(f), store.depth_mm(f), store.gt(f), store.instances(f)) for f in frame_ids]
    with FrameStoreWriter(tmp_path / "again", store.meta, palette=[(i, i, i) for i in range(11)]) as writer:
        for fid, stamp, (color, depth, gt, instances) in zip(frame_ids, stamps, frames):
            label = gt if fid in keyframes else None
            writer.add_frame(fid, stamp, color, depth, label=label, gt=gt, instances=instances, pose=poses[fid])
    assert (tmp_path / "again" / "sequence.json").read_text() == written


def test_sequence_json_numbers_are_written_back_as_they_were_read(tmp_path):
    write_store(tmp_path / "seq")
    path = tmp_path / "seq" / "sequence.json"
    data = json.loads(path.read_text())
    data.update(fx=20, fy=20.25, cx=7)  # whole numbers, as a hand-written calibration may hold them
    path.write_text(json.dumps(data, indent=1) + "\n")
    assert FrameStore(tmp_path / "seq").meta.to_json() == path.read_text()


def test_failed_write_leaves_nothing_behind(tmp_path):
    with pytest.raises(RuntimeError):
        with FrameStoreWriter(tmp_path / "seq", make_meta(), None) as writer:
            color, depth, labels = random_frame(np.random.default_rng(1))
            writer.add_frame("000000", 0.0, color, depth)
            raise RuntimeError("crash mid-sequence")
    assert list(tmp_path.iterdir()) == []


def test_keyframe_without_label_map_is_refused(tmp_path):
    with pytest.raises(InputError, match="no label map"):
        with FrameStoreWriter(tmp_path / "seq", make_meta(keyframes=["000000"]), None) as writer:
            color, depth, _ = random_frame(np.random.default_rng(1))
            writer.add_frame("000000", 0.0, color, depth)
    assert list(tmp_path.iterdir()) == []


def test_size_mismatch_is_refused_when_writing(tmp_path):
    with pytest.raises(InputError, match="frame 000000: depth is 8x12"):
        with FrameStoreWriter(tmp_path / "seq", make_meta(keyframes=[]), None) as writer:
            color, depth, _ = random_frame(np.random.default_rng(1))
            writer.add_frame("000000", 0.0, color, depth[:, :8])


def test_missing_depth_frame_names_the_file(tmp_path):
    write_store(tmp_path / "seq")
    (tmp_path / "seq" / "depth" / "000001.png").unlink()
    with pytest.raises(InputError, match=r"depth/000001\.png: file is missing"):
        FrameStore(tmp_path / "seq").validate()


def test_corrupt_png_names_the_file(tmp_path):
    write_store(tmp_path / "seq")
    path = tmp_path / "seq" / "color" / "000001.png"
    path.write_bytes(path.read_bytes()[:40])
    with pytest.raises(InputError, match=r"color/000001\.png: cannot be decoded"):
        FrameStore(tmp_path / "seq").validate()


def test_colour_depth_size_mismatch_names_the_file(tmp_path):
    write_store(tmp_path / "seq")
    write_uint16(tmp_path / "seq" / "depth" / "000002.png", np.zeros((H, W + 2), np.uint16))
    with pytest.raises(InputError, match=r"depth/000002\.png: image is 18x12, expected 16x12"):
        FrameStore(tmp_path / "seq").validate()


@pytest.mark.parametrize(
    "change, message",
    [
        ({"fx": -1.0}, "focal lengths must be positive"),
        ({"cx": 100.0}, "principal point"),
        ({"keyframes": ["999999"]}, "not frames of the sequence"),
        ({"frame_ids": ["a", "a"], "timestamps": [0.0, 1.0]}, "not unique"),
        ({"timestamps": [0.0, 0.0, 1.0]}, "increase strictly"),
        ({"frame_ids": ["a/b"], "timestamps": [0.0]}, "frame ids must be"),
        ({"bogus": 1}, "unknown keys"),
    ],
)
def test_bad_sequence_json_is_refused(tmp_path, change, message):
    write_store(tmp_path / "seq")
    path = tmp_path / "seq" / "sequence.json"
    data = json.loads(path.read_text())
    data.update(change)
    if "frame_ids" in change and "keyframes" not in change:
        data["keyframes"] = []
    path.write_text(json.dumps(data))
    with pytest.raises(InputError, match=message):
        FrameStore(tmp_path / "seq")


def test_not_a_frame_store(tmp_path):
    with pytest.raises(InputError, match="sequence.json is missing"):
        FrameStore(tmp_path)


def test_pose_file_with_nan_names_the_line(tmp_path):
    path = tmp_path / "poses.txt"
    path.write_text("0.0 0 0 0 0 0 0 1\n1.0 nan 0 0 0 0 0 1\n")
    with pytest.raises(InputError, match="line 2: pose contains NaN"):
        read_tum_poses(path)


def test_non_rigid_pose_is_refused(tmp_path):
    path = tmp_path / "poses.txt"
    path.write_text("0.0 0 0 0 0 0 0 2\n")
    with pytest.raises(InputError, match="quaternion norm"):
        read_tum_poses(path)
    scaled = np.eye(4)
    scaled[:3, :3] *= 2
    with pytest.raises(InputError, match="not a rigid transform"):
        write_tum_poses(tmp_path / "out.txt", [0.0], [scaled])
    assert not (tmp_path / "out.txt").exists()


def test_pose_store_with_wrong_count(tmp_path):
    write_store(tmp_path / "seq")
    path = tmp_path / "seq" / "poses_gt.txt"
    path.write_text("\n".join(path.read_text().splitlines()[:-1]) + "\n")
    with pytest.raises(InputError, match="2 poses for 3 frames"):
        FrameStore(tmp_path / "seq").poses_gt()


def test_tum_round_trip(tmp_path):
    poses = [pose_at(i) for i in range(5)]
    write_tum_poses(tmp_path / "p.txt", np.arange(5) * 0.1, poses)
    stamps, read = read_tum_poses(tmp_path / "p.txt")
    np.testing.assert_allclose(stamps, np.arange(5) * 0.1)
    np.testing.assert_allclose(read, np.stack(poses), atol=1e-8)


def test_image_round_trips(tmp_path):
    rng = np.random.default_rng(3)
    color, depth, labels = random_frame(rng)
    write_color(tmp_path / "c.png", color)
    np.testing.assert_array_equal(read_color(tmp_path / "c.png"), color)
    write_uint16(tmp_path / "d.png", depth)
    np.testing.assert_array_equal(read_uint16(tmp_path / "d.png"), depth)
    write_label(tmp_path / "l.png", labels, [(255, 0, 0)] * 11)
    np.testing.assert_array_equal(read_label(tmp_path / "l.png"), labels)
    with pytest.raises(InputError, match="outside the class set"):
        read_label(tmp_path / "l.png", n_classes=3)
    write_color(tmp_path / "c.jpg", color)
    assert read_color(tmp_path / "c.jpg").shape == color.shape


def test_wrong_image_kinds_are_named(tmp_path):
    rng = np.random.default_rng(4)
    color, depth, _ = random_frame(rng)
    write_color(tmp_path / "c.png", color)
    with pytest.raises(InputError, match="single-channel 16-bit"):
        read_uint16(tmp_path / "c.png")
    write_uint16(tmp_path / "d.png", depth)
    with pytest.raises(InputError, match="colour image must be 8-bit"):
        read_color(tmp_path / "d.png")
    with pytest.raises(InputError, match="label map must be"):
        read_label(tmp_path / "d.png")


def test_atomic_directory_replaces_whole(tmp_path):
    target = tmp_path / "out"
    target.mkdir()
    (target / "old.txt").write_text("old")
    with atomic_directory(target) as tmp:
        (tmp / "new.txt").write_text("new")
        assert (target / "old.txt").exists()
    assert sorted(p.name for p in target.iterdir()) == ["new.txt"]


def test_open_artifact_turns_every_failure_into_one_error_naming_the_rule(tmp_path):
    from labelprop.io.artifacts import open_artifact
    from labelprop.io.atomic import atomic_savez

    atomic_savez(tmp_path / "a.npz", x=np.arange(3))
    with open_artifact(tmp_path / "a.npz", "test file", "make_a") as data:
        assert data["x"].tolist() == [0, 1, 2]
    with pytest.raises(InputError, match="test file is missing: run the make_a rule first"):
        with open_artifact(tmp_path / "b.npz", "test file", "make_a"):
            pass
    with pytest.raises(InputError, match=r"a.npz.*unreadable test file .*re-run the make_a rule"):
        with open_artifact(tmp_path / "a.npz", "test file", "make_a") as data:
            data["y"]  # an array the file lacks
    (tmp_path / "c.npz").write_bytes(b"PK\x03\x04 truncated")
    with pytest.raises(InputError, match="unreadable test file"):
        with open_artifact(tmp_path / "c.npz", "test file", "make_a"):
            pass
    with pytest.raises(InputError, match="own message"):
        with open_artifact(tmp_path / "a.npz", "test file", "make_a"):
            raise InputError(tmp_path / "a.npz", "own message")

"""Round trips: sequences written from arrays in each dataset's format read back exactly."""

from __future__ import annotations

import json

import cv2
import numpy as np
import pytest

from labelprop.classes import ClassSet
from labelprop.datasets import nyu, sun3d
from labelprop.datasets.ingest import convert, ingest_sequence
from labelprop.datasets.real import ReadOptions
from labelprop.errors import InputError
from labelprop.io import FrameStore
from labelprop.io.tum_trajectory import pose_to_tum
from nyu_files import write_labeled_mat

W, H, N = 32, 24, 4
CLASSES = {
    "name": "tiny",
    "classes": [
        {"name": "unknown", "color": [0, 0, 0]},
        {"name": "wall", "color": [200, 0, 0], "raw": ["wall"]},
        {"name": "chair", "color": [0, 200, 0], "raw": ["chair"]},
    ],
}


def classes():
    return ClassSet.from_dict(CLASSES)


def arrays(seed=0):
    rng = np.random.default_rng(seed)
    colors = rng.integers(0, 256, (N, H, W, 3), dtype=np.uint8)
    depth = rng.integers(400, 8000, (N, H, W)).astype(np.uint16)
    depth[:, 0, :3] = 0
    poses = []
    for i in range(N):
        c, s = np.cos(0.1 * i), np.sin(0.1 * i)
        p = np.eye(4)
        p[:3, :3] = [[c, 0, s], [0, 1, 0], [-s, 0, c]]
        p[:3, 3] = [0.1 * i, -0.05 * i, 0.02]
        poses.append(p)
    return colors, depth, poses


def png(path, image):
    path.parent.mkdir(parents=True, exist_ok=True)
    if image.ndim == 3:
        image = cv2.cvtColor(image, cv2.COLOR_RGB2BGR)
    assert cv2.imwrite(str(path), image)


def check_store(store, colors, depth, poses=None):
    assert len(store.frame_ids) == N
    for i, f in enumerate(store.frame_ids):
        np.testing.assert_array_equal(store.depth_mm(f), depth[i])
        if store.meta.color_format == "png":
            np.testing.assert_array_equal(store.color(f), colors[i])
    if poses is not None:
        got = store.poses_gt()
        for i, f in enumerate(store.frame_ids):
            np.testing.assert_allclose(got[f], poses[i], atol=1e-6)


# --- 7-Scenes ------------------------------------------------------------------------
def write_sevenscenes(folder, colors, depth, poses, intrinsics=True, missing=65535):
    for i in range(N):
        png(folder / f"frame-{i:06d}.color.png", colors[i])
        d = depth[i].copy()
        d[d == 0] = missing
        png(folder / f"frame-{i:06d}.depth.png", d)
        np.savetxt(folder / f"frame-{i:06d}.pose.txt", poses[i])
    if intrinsics:
        np.savetxt(folder / "camera-intrinsics.txt", [[30.0, 0, 15.5], [0, 31.0, 11.5], [0, 0, 1]])


@pytest.mark.parametrize("missing", [0, 65535])
def test_sevenscenes_round_trip(tmp_path, missing):
    colors, depth, poses = arrays()
    write_sevenscenes(tmp_path / "src", colors, depth, poses, missing=missing)
    convert("sevenscenes", tmp_path / "src", tmp_path / "store", "seq", classes(), ReadOptions(), progress=False)
    store = FrameStore(tmp_path / "store")
    check_store(store, colors, depth, poses)
    intr = store.intrinsics
    assert (intr.fx, intr.fy, intr.cx, intr.cy) == (30.0, 31.0, 15.5, 11.5)
    assert store.keyframes == [] and store.meta.has_poses


def test_sevenscenes_default_intrinsics_and_range(tmp_path):
    colors, depth, poses = arrays()
    write_sevenscenes(tmp_path / "src", colors, depth, poses, intrinsics=False)
    options = ReadOptions(frame_start=1, frame_stride=2, intrinsics=None)
    convert("sevenscenes", tmp_path / "src", tmp_path / "store", "seq", classes(), options, progress=False)
    store = FrameStore(tmp_path / "store")
    assert store.frame_ids == ["000001", "000003"]
    intr = store.intrinsics
    assert intr.fx == pytest.approx(585.0 * W / 640) and intr.cx == pytest.approx(320.5 * W / 640 - 0.5)


def test_sevenscenes_bad_pose_and_empty(tmp_path):
    colors, depth, poses = arrays()
    write_sevenscenes(tmp_path / "src", colors, depth, poses)
    bad = tmp_path / "src" / "frame-000002.pose.txt"
    bad.write_text("1 2 3\n")
    with pytest.raises(InputError, match="frame-000002.pose.txt"):
        convert("sevenscenes", tmp_path / "src", tmp_path / "store", "seq", classes(), ReadOptions(), progress=False)
    (tmp_path / "empty").mkdir()
    with pytest.raises(InputError, match="empty sequence"):
        convert("sevenscenes", tmp_path / "empty", tmp_path / "store", "seq", classes(), ReadOptions(), progress=False)
    assert not (tmp_path / "store").exists()


# --- TUM ----------------------------------------------------------------------------
def write_tum(folder, colors, depth, poses, depth_offset=0.004, n_depth=N):
    stamps = 1305031102.0 + np.arange(N) / 30.0
    rgb, dep, gt = ["# rgb"], ["# depth"], ["# ground truth"]
    for i in range(N):
        png(folder / "rgb" / f"{stamps[i]:.6f}.png", colors[i])
        rgb.append(f"{stamps[i]:.6f} rgb/{stamps[i]:.6f}.png")
    for i in range(n_depth):
        t = stamps[i] + depth_offset
        png(folder / "depth" / f"{t:.6f}.png", (depth[i].astype(np.uint32) * 5).astype(np.uint16))
        dep.append(f"{t:.6f} depth/{t:.6f}.png")
    for i in range(N):
        gt.append(f"{stamps[i] - 0.003:.4f} " + " ".join(f"{v:.9f}" for v in pose_to_tum(poses[i])))
    (folder / "rgb.txt").write_text("\n".join(rgb) + "\n")
    (folder / "depth.txt").write_text("\n".join(dep) + "\n")
    (folder / "groundtruth.txt").write_text("\n".join(gt) + "\n")
    return stamps


def test_tum_round_trip(tmp_path):
    colors, depth, poses = arrays(1)
    src = tmp_path / "rgbd_dataset_freiburg3_fixture"
    stamps = write_tum(src, colors, depth, poses)
    convert("tum", src, tmp_path / "store", "seq", classes(), ReadOptions(), progress=False)
    store = FrameStore(tmp_path / "store")
    check_store(store, colors, depth, poses)
    np.testing.assert_allclose(store.meta.timestamps, stamps, atol=1e-6)
    assert store.intrinsics.fx == pytest.approx(535.4 * W / 640)  # freiburg3 calibration, at this size


def test_tum_count_mismatch(tmp_path):
    colors, depth, poses = arrays(1)
    write_tum(tmp_path / "src", colors, depth, poses, n_depth=2)
    with pytest.raises(InputError, match="depth.txt.*2 of 4 colour"):
        convert("tum", tmp_path / "src", tmp_path / "store", "seq", classes(), ReadOptions(), progress=False)
    write_tum(tmp_path / "far", colors, depth, poses, depth_offset=0.03)  # beyond the 0.02 s tolerance
    with pytest.raises(InputError, match="no depth"):
        convert("tum", tmp_path / "far", tmp_path / "store", "seq", classes(), ReadOptions(), progress=False)


# --- SUN3D --------------------------------------------------------------------------
def write_sun3d(folder, colors, depth, poses, annotation=None, intrinsics=True):
    for i in range(N):
        png(folder / "image" / f"{i + 1:07d}-{i * 33333:012d}.jpg", colors[i])
        png(folder / "depth" / f"{i + 1:07d}-{i * 33333 + 5000:012d}.png", sun3d.encode_depth(depth[i]))
    (folder / "extrinsics").mkdir(parents=True)
    (folder / "extrinsics" / "20130101000000.txt").write_text("0 " * 12 * N)  # older, ignored
    np.savetxt(folder / "extrinsics" / "20140101000000.txt", np.concatenate([p[:3] for p in poses]))
    if intrinsics:
        np.savetxt(folder / "intrinsics.txt", [[30.0, 0, 16.0], [0, 30.0, 12.0], [0, 0, 1]])
    if annotation is not None:
        (folder / "annotation").mkdir()
        (folder / "annotation" / "index.json").write_text(json.dumps(annotation))


def annotation(name2="chair:2", x_max=20.0):
    return {
        "objects": [{"name": "wall:1"}, {"name": name2}],
        "frames": [
            {
                "polygon": [
                    {"x": [0, 31, 31, 0], "y": [0, 0, 23, 23], "object": 0},
                    {"x": [4, x_max, x_max, 4], "y": [4, 4, 12, 12], "object": 1},
                ]
            },
            {"polygon": []},
            None,
            {"polygon": [{"x": [10, 15, 15], "y": [2, 2, 9], "object": 1}]},
        ],
    }


def test_sun3d_depth_bit_rotation():
    mm = np.array([0, 1, 1000, 8191, 9870], dtype=np.uint16)
    np.testing.assert_array_equal(sun3d.decode_depth(sun3d.encode_depth(mm)), mm)
    assert sun3d.decode_depth(np.array([8], dtype=np.uint16))[0] == 1  # raw 8 = 1 << 3 -> 1 mm


def test_sun3d_round_trip_with_keyframes(tmp_path):
    colors, depth, poses = arrays(2)
    write_sun3d(tmp_path / "src", colors, depth, poses, annotation())
    convert(
        "sun3d",
        tmp_path / "src",
        tmp_path / "store",
        "seq",
        classes(),
        ReadOptions(association_tolerance=0.05),
        progress=False,
    )
    store = FrameStore(tmp_path / "store")
    check_store(store, colors, depth, poses)
    assert store.meta.color_format == "jpg"
    assert store.keyframes == ["0000001", "0000004"]
    label = store.label("0000001")
    assert label[0, 0] == 1 and label[8, 10] == 2 and label[8, 22] == 1  # chair painted over wall
    assert (label == 2).sum() == 17 * 9
    assert store.label("0000004")[5, 14] == 2 and store.label("0000004")[20, 5] == 0


def test_sun3d_keyframes_survive_stride(tmp_path):
    colors, depth, poses = arrays(2)
    write_sun3d(tmp_path / "src", colors, depth, poses, annotation())
    options = ReadOptions(association_tolerance=0.05, frame_stride=2)
    convert("sun3d", tmp_path / "src", tmp_path / "store", "seq", classes(), options, progress=False)
    assert FrameStore(tmp_path / "store").frame_ids == ["0000001", "0000003", "0000004"]


def test_sun3d_bad_input(tmp_path, caplog):
    colors, depth, poses = arrays(2)
    write_sun3d(tmp_path / "noK", colors, depth, poses, intrinsics=False)
    with pytest.raises(InputError, match="intrinsics.txt"):
        convert("sun3d", tmp_path / "noK", tmp_path / "store", "s", classes(), ReadOptions(), progress=False)
    write_sun3d(tmp_path / "out", colors, depth, poses, annotation(x_max=40.0))
    with pytest.raises(InputError, match="index.json.*outside the 32x24 image"):
        convert(
            "sun3d",
            tmp_path / "out",
            tmp_path / "store",
            "s",
            classes(),
            ReadOptions(association_tolerance=0.05),
            progress=False,
        )
    assert not (tmp_path / "store").exists()
    write_sun3d(tmp_path / "unk", colors, depth, poses, annotation(name2="spaceship:1"))
    with pytest.raises(InputError, match="spaceship"):
        convert(
            "sun3d",
            tmp_path / "unk",
            tmp_path / "store",
            "s",
            classes(),
            ReadOptions(association_tolerance=0.05, unknown_names="error"),
            progress=False,
        )
    with caplog.at_level("WARNING", logger="labelprop"):
        convert(
            "sun3d",
            tmp_path / "unk",
            tmp_path / "store",
            "s",
            classes(),
            ReadOptions(association_tolerance=0.05),
            progress=False,
        )
    assert "spaceship:1" in caplog.text
    assert (FrameStore(tmp_path / "store").label("0000001") == 2).sum() == 0


def test_ingest_sequence_from_config(tmp_path):
    colors, depth, poses = arrays(2)
    write_sun3d(tmp_path / "root" / "place" / "scan", colors, depth, poses, annotation())
    dataset = {"name": "sun3d", "root": str(tmp_path / "root"), "association_tolerance": 0.05}
    ingest_sequence(dataset, {"name": "place__scan", "frames": 2}, CLASSES, tmp_path / "store", progress=False)
    assert FrameStore(tmp_path / "store").frame_ids == ["0000001", "0000002"]
    with pytest.raises(InputError, match="dataset.root"):
        ingest_sequence({"name": "tum", "root": None}, {"name": "x"}, CLASSES, tmp_path / "s2", progress=False)


# --- NYU ------------------------------------------------------------------------------
def test_nyu_disparity_to_metres():
    raw = np.array([0, 500, 1000, 1083, 1084, 2047])
    m = nyu.raw_to_metres(raw)
    np.testing.assert_allclose(m[:3], 351.3 / (1092.5 - raw[:3]))
    assert m[3] == 0.0  # 37 m: beyond the 10 m range
    assert m[4] == 0.0 and m[5] == 0.0


def nyu_raw_values(depth_mm):
    """Raw disparity whose metres are as close as the 11-bit format allows to depth_mm."""
    metres = depth_mm / 1000.0
    raw = np.where(metres > 0, np.round(1092.5 - 351.3 / np.maximum(metres, 1e-3)), 2047)
    return np.clip(raw, 0, 2047).astype(np.uint16)


def write_nyu(folder, colors, depth):
    folder.mkdir(parents=True)
    for i in range(N):
        t = 1294439283.0 + i / 30.0
        png(folder / f"r-{t + 0.01:.6f}-{i}.ppm", colors[i])
        raw = nyu_raw_values(depth[i])
        png(folder / f"d-{t:.6f}-{i}.pgm", raw.byteswap())  # NYU writes little-endian into PGM
        (folder / f"a-{t:.6f}-{i}.dump").write_bytes(b"\0" * 16)


def test_nyu_raw_round_trip(tmp_path):
    colors, depth, _ = arrays(3)
    write_nyu(tmp_path / "bedroom_0001", colors, depth)
    options = ReadOptions(association_tolerance=0.05, nyu_register_depth=False)
    convert("nyu", tmp_path / "bedroom_0001", tmp_path / "store", "bedroom_0001", classes(), options, progress=False)
    store = FrameStore(tmp_path / "store")
    expected = nyu.raw_to_metres(nyu_raw_values(depth[0]))
    np.testing.assert_array_equal(store.depth_mm(store.frame_ids[0]), np.round(expected * 1000).astype(np.uint16))
    # the 11-bit disparity quantises depth: half a raw step is d^2 / (2 * 351.3) metres
    step_mm = 0.5 * (depth[0] / 1000.0) ** 2 / 351.3 * 1000.0 + 1.0
    assert np.all(np.abs(store.depth_mm(store.frame_ids[0]).astype(int) - depth[0]) <= step_mm)
    np.testing.assert_array_equal(store.color(store.frame_ids[2]), colors[2])
    assert store.keyframes == [] and not store.meta.has_poses


def test_nyu_register_depth_moves_into_colour_camera():
    metres = np.full((480, 640), 2.0)
    registered = nyu.register_depth(metres)
    centre = registered[200:280, 280:360]
    assert np.all(np.abs(centre[centre > 0] - 2.0) < 0.01) and (centre > 0).mean() > 0.7
    # colour focal length is ~11 % shorter: the depth footprint shrinks inside the colour image
    assert registered[:, :20].max() == 0 or (registered[:, :20] > 0).mean() < 0.5


def test_nyu_labeled_mat(tmp_path, caplog):
    colors, depth, _ = arrays(4)
    raw_labels = np.zeros((N, H, W), dtype=np.uint16)
    raw_labels[:, :10] = 2  # 'wall'
    raw_labels[:, 15:, 5:9] = 1  # 'chair'
    raw_labels[:, 20:, 20:] = 3  # 'lamp' (not in the class set)
    names = ["chair", "wall", "lamp"]
    scenes = ["kitchen_0003", "bedroom_0001", "bedroom_0001", "kitchen_0003"]
    raw_files = [f"{s}/d-{1294439283.0 + i:.6f}-{i}.pgm" for i, s in enumerate(scenes)]
    mat = tmp_path / "nyu_depth_v2_labeled.mat"
    write_labeled_mat(mat, colors, depth / 1000.0, raw_labels, names, scenes, raw_files)
    with caplog.at_level("WARNING", logger="labelprop"):
        convert("nyu", mat, tmp_path / "store", "bedroom_0001", classes(), ReadOptions(), progress=False)
    assert "lamp" in caplog.text
    store = FrameStore(tmp_path / "store")
    assert store.frame_ids == ["000002", "000003"] and store.keyframes == store.frame_ids and store.meta.has_gt
    np.testing.assert_array_equal(store.color("000002"), colors[1])
    np.testing.assert_array_equal(store.depth_mm("000003"), depth[2])
    expected = np.array([0, 2, 1, 0], dtype=np.uint8)[raw_labels[1]]
    np.testing.assert_array_equal(store.label("000002"), expected)
    np.testing.assert_array_equal(store.gt("000002"), expected)
    with pytest.raises(InputError, match="no labelled frames of scene 'office_0001'"):
        convert("nyu", mat, tmp_path / "s2", "office_0001", classes(), ReadOptions(), progress=False)


def test_nyu_raw_with_labeled_keyframes(tmp_path):
    colors, depth, _ = arrays(3)
    write_nyu(tmp_path / "bedroom_0001", colors, depth)
    d_names = sorted(p.name for p in (tmp_path / "bedroom_0001").glob("d-*.pgm"))
    labels = np.ones((1, H, W), dtype=np.uint16)
    mat = tmp_path / "labeled.mat"
    write_labeled_mat(
        mat, colors[:1], depth[:1] / 1000.0, labels, ["wall"], ["bedroom_0001"], [f"bedroom_0001/{d_names[2]}"]
    )
    options = ReadOptions(association_tolerance=0.05, nyu_labeled_mat=str(mat), nyu_register_depth=False)
    convert("nyu", tmp_path / "bedroom_0001", tmp_path / "store", "bedroom_0001", classes(), options, progress=False)
    store = FrameStore(tmp_path / "store")
    assert store.keyframes == [store.frame_ids[2]]
    assert np.all(store.label(store.frame_ids[2]) == 1)

"""ScanNet .sens (labelprop.datasets.scannet) on files written here in the layout of ScanNet's
SensorData reader (version 4), by a writer of their own: colour, depth, intrinsics and poses read
back, and a file cut short, a lost pose and an unread depth codec stop or warn as documented."""

from __future__ import annotations

import struct
import zlib

import cv2
import numpy as np
import pytest

from labelprop.classes import ClassSet
from labelprop.datasets.ingest import convert
from labelprop.datasets.real import ReadOptions
from labelprop.errors import InputError
from labelprop.io import FrameStore

N = 5
DEPTH_SIZE = (32, 24)
DEPTH_K = (28.0, 29.0, 15.5, 11.5)
CLASSES = ClassSet.from_dict({"name": "tiny", "classes": [{"name": "unknown", "color": [0, 0, 0]}]})


def matrix(fx, fy, cx, cy):
    return np.array([[fx, 0, cx, 0], [0, fy, cy, 0], [0, 0, 1, 0], [0, 0, 0, 1]], dtype=np.float32)


def poses():
    out = []
    for i in range(N):
        c, s = np.cos(0.2 * i), np.sin(0.2 * i)
        p = np.eye(4, dtype=np.float32)
        p[:3, :3] = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
        p[:3, 3] = [0.1 * i, 0.2, 1.5]
        out.append(p)
    return out


def write_sens(path, colors, depths, cameras, color_type=1, depth_type=1, shift=1000.0, timestamps=None):
    """A .sens file: header, then per frame pose, timestamps, byte counts and the encoded images
    (colour 0 raw RGB / 1 PNG / 2 JPEG, depth 1 zlib of little-endian uint16)."""
    ch, cw = colors[0].shape[:2]
    dh, dw = depths[0].shape
    sensor = b"StructureSensor"
    out = [struct.pack("<IQ", 4, len(sensor)), sensor]
    for m in (matrix(cw, cw, cw / 2, ch / 2), np.eye(4), matrix(*DEPTH_K), np.eye(4)):
        out.append(np.asarray(m, dtype="<f4").tobytes())
    out.append(struct.pack("<iiIIIIfQ", color_type, depth_type, cw, ch, dw, dh, shift, len(colors)))
    for i, (color, depth, pose) in enumerate(zip(colors, depths, cameras)):
        if color_type == 0:
            color_bytes = color.tobytes()
        else:
            ext = ".png" if color_type == 1 else ".jpg"
            color_bytes = cv2.imencode(ext, cv2.cvtColor(color, cv2.COLOR_RGB2BGR))[1].tobytes()
        depth_bytes = zlib.compress(depth.astype("<u2").tobytes())
        stamp = 1_000_000 + 33_333 * i if timestamps is None else timestamps[i]
        out.append(np.asarray(pose, dtype="<f4").tobytes())
        out.append(struct.pack("<QQQQ", stamp, stamp + 500, len(color_bytes), len(depth_bytes)))
        out += [color_bytes, depth_bytes]
    out.append(struct.pack("<Q", 0))  # no IMU frames
    path.write_bytes(b"".join(out))
    return path


def scene(seed=0, color_size=DEPTH_SIZE):
    rng = np.random.default_rng(seed)
    w, h = color_size
    y, x = np.mgrid[0:h, 0:w]
    colors = [np.dstack([x * 255 // w, y * 255 // h, np.full_like(x, 50 * i)]).astype(np.uint8) for i in range(N)]
    depths = [rng.integers(500, 6000, DEPTH_SIZE[::-1]).astype(np.uint16) for _ in range(N)]
    for depth in depths:
        depth[0, :4] = 0
    return colors, depths


def ingest(source, store, **options):
    convert("scannet", source, store, "scene0000_00", CLASSES, ReadOptions(**options), progress=False)
    return FrameStore(store)


@pytest.mark.parametrize("color_type", [0, 1])
def test_sens_reads_back_frames_intrinsics_and_poses(tmp_path, color_type):
    colors, depths = scene()
    folder = tmp_path / "scans" / "scene0000_00"
    folder.mkdir(parents=True)
    write_sens(folder / "scene0000_00.sens", colors, depths, poses(), color_type=color_type)
    store = ingest(folder, tmp_path / "store")  # the scan's folder, as ScanNet lays it out
    assert store.frame_ids == [f"{i:06d}" for i in range(N)] and store.meta.dataset == "scannet"
    for i, frame in enumerate(store.frame_ids):
        np.testing.assert_array_equal(store.color(frame), colors[i])
        np.testing.assert_array_equal(store.depth_mm(frame), depths[i])
    np.testing.assert_allclose(store.meta.timestamps, 1.0 + 0.033333 * np.arange(N), atol=1e-9)
    intr = store.intrinsics
    assert (intr.fx, intr.fy, intr.cx, intr.cy, intr.width, intr.height) == (*DEPTH_K, *DEPTH_SIZE)
    got = store.poses_gt()
    for i, frame in enumerate(store.frame_ids):
        np.testing.assert_allclose(got[frame], poses()[i], atol=1e-6)
    assert (tmp_path / "store" / "poses_gt.txt").is_file() and store.meta.extra["sensor"] == "StructureSensor"


def test_larger_jpeg_colour_is_resized_onto_the_depth_grid_and_depth_shift_applies(tmp_path):
    colors, depths = scene(1, color_size=(64, 48))
    sens = write_sens(tmp_path / "s.sens", colors, [d * 2 for d in depths], poses(), color_type=2, shift=2000.0)
    store = ingest(sens, tmp_path / "store", frame_start=1, frame_stride=2)
    assert store.frame_ids == ["000001", "000003"] and store.meta.color_format == "jpg"
    assert store.size == DEPTH_SIZE
    np.testing.assert_array_equal(store.depth_mm("000003"), depths[3])
    expected = cv2.resize(colors[3], DEPTH_SIZE, interpolation=cv2.INTER_AREA).astype(int)
    assert np.abs(store.color("000003").astype(int) - expected).mean() < 3  # JPEG, twice


def test_a_file_cut_short_names_the_frame_and_writes_nothing(tmp_path):
    colors, depths = scene()
    whole = write_sens(tmp_path / "whole.sens", colors, depths, poses()).read_bytes()
    cut = tmp_path / "cut.sens"
    cut.write_bytes(whole[: len(whole) - 8 - 10])  # the last frame's final 10 bytes and the IMU count gone
    with pytest.raises(InputError) as error:
        ingest(cut, tmp_path / "store")
    message = str(error.value)
    assert error.value.path == cut and f"ends inside frame {N - 1} of the {N} its header announces" in message
    assert f"dataset.frame_stop={N - 1}" in message and "cut short" in message
    assert not (tmp_path / "store").exists()
    store = ingest(cut, tmp_path / "store", frame_stop=N - 1)  # the frames before it, as the error says
    assert len(store.frame_ids) == N - 1
    cut.write_bytes(whole[:100])
    with pytest.raises(InputError, match="ends inside the header"):
        ingest(cut, tmp_path / "store2")
    assert not (tmp_path / "store2").exists()


def test_lost_tracking_drops_its_frames_and_missing_timestamps_fall_back_to_the_frame_rate(tmp_path, caplog):
    colors, depths = scene(2)
    cameras = poses()
    cameras[2] = np.full((4, 4), -np.inf, dtype=np.float32)  # how ScanNet marks a lost pose
    sens = write_sens(tmp_path / "s.sens", colors, depths, cameras, timestamps=[0] * N)
    with caplog.at_level("WARNING", logger="labelprop"):
        store = ingest(sens, tmp_path / "store")
    assert "1 of 5 frames have no pose" in caplog.text
    assert store.frame_ids == ["000000", "000001", "000003", "000004"]
    np.testing.assert_allclose(store.meta.timestamps, np.array([0, 1, 3, 4]) / 30.0)


def test_unread_formats_are_refused_naming_the_file(tmp_path):
    colors, depths = scene()
    occi = write_sens(tmp_path / "occi.sens", colors, depths, poses(), depth_type=2)
    with pytest.raises(InputError, match="occi_ushort"):
        ingest(occi, tmp_path / "store")
    old = tmp_path / "old.sens"
    old.write_bytes(struct.pack("<I", 3) + occi.read_bytes()[4:])
    with pytest.raises(InputError, match="version 3"):
        ingest(old, tmp_path / "store")
    (tmp_path / "empty").mkdir()
    with pytest.raises(InputError, match=r"holds no \.sens file"):
        ingest(tmp_path / "empty", tmp_path / "store")
    assert not (tmp_path / "store").exists()

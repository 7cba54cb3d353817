"""ROS bags (labelprop.datasets.rosbag) on bags written by rosbags' own writers (ROS 1 .bag, ROS 2
sqlite3 and mcap), with the typestores' serializers: RealSense topic names picked, colour and
depth paired by time, intrinsics from camera_info, and the bags that cannot be read as RGB-D
stopping with one error that names the bag and what to do."""

from __future__ import annotations

import json

import cv2
import numpy as np
import pytest
from rosbags.rosbag1 import Writer as Ros1Writer
from rosbags.rosbag2 import StoragePlugin
from rosbags.rosbag2 import Writer as Ros2Writer
from rosbags.typesys import Stores, get_typestore

from labelprop.classes import ClassSet
from labelprop.cli.__main__ import main
from labelprop.datasets.ingest import convert, ingest_sequence
from labelprop.datasets.real import ReadOptions
from labelprop.errors import InputError
from labelprop.io import FrameStore

W, H, N = 32, 24, 4
T0 = 1_700_000_000.0
K = (30.0, 31.0, 15.5, 11.5)
COLOR, DEPTH, INFO = "/camera/color/image_raw", "/camera/aligned_depth_to_color/image_raw", "/camera/color/camera_info"
CLASSES = ClassSet.from_dict({"name": "tiny", "classes": [{"name": "unknown", "color": [0, 0, 0]}]})


def frames(seed=0):
    rng = np.random.default_rng(seed)
    colors = rng.integers(0, 256, (N, H, W, 3), dtype=np.uint8)
    depth = rng.integers(400, 8000, (N, H, W)).astype(np.uint16)
    depth[:, 0, :3] = 0
    return colors, depth


class Bag:
    """One bag being written, ROS 1 or ROS 2, whatever the storage: topics added as messages come."""

    def __init__(self, path, storage="ros1"):
        self.ros1 = storage == "ros1"
        self.store = get_typestore(Stores.ROS1_NOETIC if self.ros1 else Stores.ROS2_HUMBLE)
        if self.ros1:
            self.writer = Ros1Writer(path)
        else:
            plugin = StoragePlugin.SQLITE3 if storage == "sqlite3" else StoragePlugin.MCAP
            self.writer = Ros2Writer(path, version=9, storage_plugin=plugin)
        self.connections = {}

    def __enter__(self):
        self.writer.open()
        return self

    def __exit__(self, *exc):
        self.writer.close()

    def header(self, seconds):
        t = self.store.types
        stamp = t["builtin_interfaces/msg/Time"](sec=int(seconds), nanosec=int(round((seconds % 1) * 1e9)))
        fields = {"seq": 0} if self.ros1 else {}
        return t["std_msgs/msg/Header"](**fields, stamp=stamp, frame_id="camera")

    def write(self, topic, message, seconds):
        kind = message.__msgtype__
        if topic not in self.connections:
            self.connections[topic] = self.writer.add_connection(topic, kind, typestore=self.store)
        serialize = self.store.serialize_ros1 if self.ros1 else self.store.serialize_cdr
        self.writer.write(self.connections[topic], int(round(seconds * 1e9)), serialize(message, kind))

    def image(self, topic, seconds, pixels, encoding, bigendian=False):
        pixels = np.ascontiguousarray(pixels.astype(pixels.dtype.newbyteorder(">" if bigendian else "<")))
        height, width = pixels.shape[:2]
        step = pixels.nbytes // height
        data = np.frombuffer(pixels.tobytes(), dtype=np.uint8)
        message = self.store.types["sensor_msgs/msg/Image"](
            header=self.header(seconds),
            height=height,
            width=width,
            encoding=encoding,
            is_bigendian=int(bigendian),
            step=step,
            data=data,
        )
        self.write(topic, message, seconds)

    def compressed(self, topic, seconds, rgb):
        ok, jpeg = cv2.imencode(".jpg", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_JPEG_QUALITY, 95])
        message = self.store.types["sensor_msgs/msg/CompressedImage"](
            header=self.header(seconds), format="rgb8; jpeg compressed bgr8", data=jpeg.ravel()
        )
        self.write(topic, message, seconds)

    def camera_info(self, topic, seconds, camera=K, size=(W, H)):
        fx, fy, cx, cy = camera
        matrix = np.array([fx, 0, cx, 0, fy, cy, 0, 0, 1], dtype=float)
        projection = np.array([fx, 0, cx, 0, 0, fy, cy, 0, 0, 0, 1, 0], dtype=float)
        t = self.store.types
        names = ("D", "K", "R", "P") if self.ros1 else ("d", "k", "r", "p")
        arrays = dict(zip(names, (np.zeros(5), matrix, np.eye(3).ravel(), projection)))
        roi = t["sensor_msgs/msg/RegionOfInterest"](x_offset=0, y_offset=0, height=0, width=0, do_rectify=False)
        message = t["sensor_msgs/msg/CameraInfo"](
            header=self.header(seconds),
            height=size[1],
            width=size[0],
            distortion_model="plumb_bob",
            binning_x=0,
            binning_y=0,
            roi=roi,
            **arrays,
        )
        self.write(topic, message, seconds)


def write_bag(path, write_frame, storage="ros1", rate=30.0):
    """A bag of N frames, `write_frame(bag, i, t)` writing the messages of frame i at time t."""
    with Bag(path, storage) as bag:
        for i in range(N):
            write_frame(bag, i, T0 + i / rate)
    return path


def realsense_bag(path, colors, depth, depth_topic=DEPTH, extras=True):
    """A bag as realsense-ros records it with align_depth: colour, aligned depth 4 ms later and the
    colour camera_info, beside the topics a reader must pass over (unaligned depth, infrared, a
    JPEG copy of colour, the depth camera's own camera_info)."""

    def write_frame(bag, i, t):
        bag.camera_info(INFO, t)
        bag.image(COLOR, t, colors[i], "rgb8")
        if depth_topic:
            bag.image(depth_topic, t + 0.004, depth[i], "16UC1")
            bag.camera_info(depth_topic.rsplit("/", 1)[0] + "/camera_info", t)
        if extras:
            bag.compressed(COLOR + "/compressed", t, colors[i])
            bag.image("/camera/depth/image_rect_raw", t + 0.002, depth[i][:12, :16], "16UC1")
            bag.camera_info("/camera/depth/camera_info", t, (15.0, 15.0, 8.0, 6.0), (16, 12))
            bag.image("/camera/infra1/image_rect_raw", t, colors[i][:, :, 0], "mono8")
            bag.camera_info("/camera/infra1/camera_info", t, (0.0, 0.0, 0.0, 0.0))  # uncalibrated: K all zeros

    return write_bag(path, write_frame)


def ingest(source, store, **options):
    convert("rosbag", source, store, "cam", CLASSES, ReadOptions(**options), progress=False)
    return FrameStore(store)


def test_realsense_ros1_bag_picks_its_topics_and_reads_back_exactly(tmp_path):
    colors, depth = frames()
    store = ingest(realsense_bag(tmp_path / "rec.bag", colors, depth), tmp_path / "store")
    assert len(store.frame_ids) == N and store.frame_ids[0] == f"{T0:.6f}" and not store.meta.has_poses
    np.testing.assert_allclose(store.meta.timestamps, T0 + np.arange(N) / 30.0, atol=1e-6)
    for i, frame in enumerate(store.frame_ids):
        np.testing.assert_array_equal(store.color(frame), colors[i])
        np.testing.assert_array_equal(store.depth_mm(frame), depth[i])
    intr = store.intrinsics
    assert (intr.fx, intr.fy, intr.cx, intr.cy, intr.width, intr.height) == (*K, W, H)
    extra = store.meta.extra
    assert (extra["color_topic"], extra["depth_topic"], extra["camera_info_topic"]) == (COLOR, DEPTH, INFO)


@pytest.mark.parametrize("storage", ["sqlite3", "mcap"])
def test_ros2_bag_folder_and_storage_file_with_bgr8_and_metres(tmp_path, storage):
    """ROS 2: bgr8 colour, 32FC1 depth in metres (NaN = no return), read from the bag folder
    (metadata.yaml) and from its .db3/.mcap file alone."""
    colors, depth = frames(1)
    metres = depth.astype(np.float32) / 1000.0
    metres[depth == 0] = np.nan

    def write_frame(bag, i, t):
        bag.image(COLOR, t, colors[i][:, :, ::-1], "bgr8")
        bag.image(DEPTH, t - 0.003, metres[i], "32FC1")
        bag.camera_info(INFO, t)

    folder = write_bag(tmp_path / "rec", write_frame, storage, rate=15.0)
    storage_file = next(p for p in folder.iterdir() if p.suffix in (".db3", ".mcap"))
    for k, source in enumerate((folder, storage_file)):
        store = ingest(source, tmp_path / f"store{k}")
        for i, frame in enumerate(store.frame_ids):
            np.testing.assert_array_equal(store.color(frame), colors[i])
            np.testing.assert_array_equal(store.depth_mm(frame), depth[i])


def test_compressed_colour_big_endian_depth_and_a_depth_scale(tmp_path):
    """JPEG colour (CompressedImage) is stored as JPEG; big-endian 16UC1 at 5000 counts per metre."""
    _, depth = frames(2)
    y, x = np.mgrid[0:H, 0:W]
    colors = [np.dstack([x * 8, y * 10, np.full_like(x, 40 * i)]).astype(np.uint8) for i in range(N)]  # smooth

    def write_frame(bag, i, t):
        bag.compressed(COLOR + "/compressed", t, colors[i])
        bag.image(DEPTH, t, depth[i] * 5, "16UC1", bigendian=True)
        bag.camera_info(INFO, t)

    store = ingest(write_bag(tmp_path / "rec.bag", write_frame), tmp_path / "store", depth_scale=5000.0)
    assert store.meta.color_format == "jpg"
    for i, frame in enumerate(store.frame_ids):
        np.testing.assert_array_equal(store.depth_mm(frame), depth[i])
        assert np.abs(store.color(frame).astype(int) - colors[i]).mean() < 3  # JPEG, twice


def test_a_bag_without_a_depth_topic_names_the_bag_its_topics_and_the_option(tmp_path):
    colors, depth = frames()
    bag = realsense_bag(tmp_path / "rec.bag", colors, depth, depth_topic=None, extras=False)
    with pytest.raises(InputError) as error:
        ingest(bag, tmp_path / "store")
    message = str(error.value)
    assert error.value.path == bag and "has no depth image topic" in message
    assert f"its topics: {INFO} (sensor_msgs/CameraInfo), {COLOR} (sensor_msgs/Image);" in message
    assert "--depth-topic (dataset.depth_topic)" in message
    assert not (tmp_path / "store").exists()


@pytest.mark.parametrize("storage", ["ros1", "mcap"])
def test_a_bag_cut_short_stops_naming_it(tmp_path, storage):
    colors, depth = frames()

    def write_frame(bag, i, t):
        bag.image(COLOR, t, colors[i], "rgb8")
        bag.image(DEPTH, t, depth[i], "16UC1")
        bag.camera_info(INFO, t)

    written = write_bag(tmp_path / ("rec.bag" if storage == "ros1" else "rec"), write_frame, storage)
    whole = written if storage == "ros1" else next(written.glob("*.mcap"))
    cut = tmp_path / f"cut{whole.suffix}"
    cut.write_bytes(whole.read_bytes()[: whole.stat().st_size // 2])
    with pytest.raises(InputError) as error:
        ingest(cut, tmp_path / "store")
    assert error.value.path == cut and "damaged or cut short; copy it again" in str(error.value)
    assert not (tmp_path / "store").exists()


def test_depth_in_the_depth_camera_is_refused_and_a_named_topic_is_checked(tmp_path):
    colors, depth = frames()

    def write_frame(bag, i, t):
        bag.image(COLOR, t, colors[i], "rgb8")
        bag.camera_info(INFO, t)
        bag.image("/camera/depth/image_rect_raw", t, depth[i], "16UC1")
        bag.camera_info("/camera/depth/camera_info", t, (25.0, 25.0, 16.0, 12.0))

    bag = write_bag(tmp_path / "rec.bag", write_frame)
    with pytest.raises(InputError, match="seen by another camera than colour .*align_depth.enable:=true"):
        ingest(bag, tmp_path / "store")
    with pytest.raises(InputError, match="depth_topic='/camera/depth' is not a sensor_msgs/Image topic of this bag"):
        ingest(bag, tmp_path / "store", depth_topic="/camera/depth")
    assert not (tmp_path / "store").exists()


def test_two_colour_topics_need_one_named(tmp_path):
    colors, depth = frames()

    def write_frame(bag, i, t):
        for topic in ("/left/color/image_raw", "/right/color/image_raw"):
            bag.image(topic, t, colors[i], "rgb8")
            bag.camera_info(topic.replace("image_raw", "camera_info"), t)
        bag.image("/left/aligned_depth_to_color/image_raw", t, depth[i], "16UC1")

    bag = write_bag(tmp_path / "rec.bag", write_frame)
    with pytest.raises(InputError, match="several colour image topics .* --color-topic"):
        ingest(bag, tmp_path / "store")
    store = ingest(bag, tmp_path / "store", color_topic="/right/color/image_raw")
    assert store.meta.extra["camera_info_topic"] == "/right/color/camera_info" and len(store.frame_ids) == N


def test_labelprop_ingest_of_a_bag_file_keeps_annotations_at_reingest(tmp_path, capsys):
    """`labelprop ingest rosbag rec.bag cam` links the bag into results/sources/cam/ under its own
    name beside annotations/, so the workflow's ingest of the file reads the keyframes too."""
    from labelprop.cli.project import Project
    from labelprop.cli.run import import_annotations
    from labelprop.labelme.annotation_folder import write_stubs

    colors, depth = frames()
    bag = realsense_bag(tmp_path / "rec.bag", colors, depth)
    assert main(["-C", str(tmp_path), "ingest", "rosbag", str(bag), "cam"]) == 0
    project = Project("cam", tmp_path)
    assert (project.source_link / "rec.bag").resolve() == bag.resolve()
    config = project.config()
    assert config["dataset"]["name"] == "rosbag" and "override /poses: odometry" in project.experiment_file.read_text()
    store = FrameStore(project.store(config))
    stub = write_stubs(store, project.annotations, [store.frame_ids[1]])[0]
    document = json.loads(stub.read_text())
    document["shapes"] = [{"label": "wall", "points": [[0, 0], [W - 1, 0], [0, H - 1]], "shape_type": "polygon"}]
    stub.write_text(json.dumps(document))
    import_annotations(project, config)
    spec = config["experiment"]["propagation_sequences"][0]
    ingest_sequence(config["dataset"], spec, config["classes"]["propagation"], store.root, progress=False)
    assert FrameStore(store.root).keyframes == [store.frame_ids[1]]

"""The plain folder format for one's own recordings (labelprop.datasets.folder), on real frames:
7-Scenes redkitchen copied into color/, depth/, intrinsics.txt, poses.txt, and the 5-frame
sample with Open3D's camera_primesense.json as intrinsics.json."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from labelprop.classes import load_class_set
from labelprop.datasets.ingest import convert
from labelprop.datasets.real import ReadOptions
from labelprop.datasets.sevenscenes import read_pose
from labelprop.errors import InputError
from labelprop.io import FrameStore, read_uint16, write_tum_poses
from labelprop.shared_data import SharedDataMissing, find_shared_data


def folder_from_sevenscenes(source: Path, out: Path, frames: int, poses: bool = True) -> Path:
    """Copy the first `frames` 7-Scenes frames into the plain folder format (also used by test_cli)."""
    (out / "color").mkdir(parents=True)
    (out / "depth").mkdir()
    matrices = []
    for n in range(frames):
        shutil.copy(source / f"frame-{n:06d}.color.jpg", out / "color" / f"{n:06d}.jpg")
        shutil.copy(source / f"frame-{n:06d}.depth.png", out / "depth" / f"{n:06d}.png")
        matrices.append(read_pose(source / f"frame-{n:06d}.pose.txt"))
    shutil.copy(source / "camera-intrinsics.txt", out / "intrinsics.txt")
    if poses:
        write_tum_poses(out / "poses.txt", [n / 30.0 for n in range(frames)], matrices)
    return out


def folder_from_sample(rgbd: Path, out: Path) -> Path:
    """The 5-frame rendered sample as a folder recording, Open3D JSON intrinsics, no poses."""
    shutil.copytree(rgbd / "color", out / "color")
    shutil.copytree(rgbd / "depth", out / "depth")
    shutil.copy(rgbd / "camera_primesense.json", out / "intrinsics.json")
    return out


def shared(*parts: str) -> Path:
    try:
        return find_shared_data(*parts)
    except SharedDataMissing as missing:
        pytest.skip(str(missing))


def ingest(source: Path, store: Path, **options) -> FrameStore:
    convert("folder", source, store, source.name, load_class_set("paper1"), ReadOptions(**options), progress=False)
    return FrameStore(store)


def test_sevenscenes_frames_as_a_folder(redkitchen, tmp_path):
    source = folder_from_sevenscenes(redkitchen, tmp_path / "kitchen", 6)
    store = ingest(source, tmp_path / "store")
    assert store.frame_ids == [f"{n:06d}" for n in range(6)] and store.meta.dataset == "folder"
    assert (store.intrinsics.fx, store.intrinsics.cx) == (585.0, 320.0) and store.meta.has_poses
    assert np.array_equal(store.depth_mm("000003"), read_uint16(source / "depth" / "000003.png"))
    assert np.allclose(store.poses_gt()["000005"], read_pose(redkitchen / "frame-000005.pose.txt"), atol=1e-6)


def test_sample_with_open3d_json_intrinsics_and_no_poses(tmp_path):
    source = folder_from_sample(shared("format-samples", "rgbd"), tmp_path / "living")
    store = ingest(source, tmp_path / "store")
    intr = store.intrinsics
    assert (intr.fx, intr.fy, intr.cx, intr.cy) == (525.0, 525.0, 319.5, 239.5)
    assert len(store.frame_ids) == 5 and not store.meta.has_poses and store.meta.color_format == "jpg"


def test_depth_scale_converts_to_millimetres(redkitchen, tmp_path):
    """500 counts per metre: each count is 2 mm."""
    source = folder_from_sevenscenes(redkitchen, tmp_path / "kitchen", 1, poses=False)
    counts = ingest(source, tmp_path / "mm").depth_mm("000000").astype(int)
    scaled = ingest(source, tmp_path / "scaled", depth_scale=500.0).depth_mm("000000").astype(int)
    measured = (counts > 0) & (counts < 30000)
    assert np.array_equal(scaled[measured], 2 * counts[measured])


@pytest.mark.parametrize(
    "breakage, named, says",
    [
        ("no_depth_folder", "depth", "depth folder is missing"),
        ("one_depth_missing", "000002.png", "depth frame is missing"),
        ("no_intrinsics", "kitchen", "no intrinsics.json or intrinsics.txt"),
        ("short_poses", "poses.txt", "holds 2 poses for 3 colour frames"),
    ],
)
def test_broken_folders_name_the_file_and_the_fix(redkitchen, tmp_path, breakage, named, says):
    source = folder_from_sevenscenes(redkitchen, tmp_path / "kitchen", 3)
    if breakage == "no_depth_folder":
        shutil.rmtree(source / "depth")
    elif breakage == "one_depth_missing":
        (source / "depth" / "000002.png").unlink()
    elif breakage == "no_intrinsics":
        (source / "intrinsics.txt").unlink()
    else:
        lines = (source / "poses.txt").read_text().splitlines()
        (source / "poses.txt").write_text("\n".join(lines[:-1]) + "\n")
    with pytest.raises(InputError) as error:
        ingest(source, tmp_path / "store")
    assert error.value.path.name == named and says in str(error.value)
    assert not (tmp_path / "store").exists()


def labelme_file(
    path: Path, frame_id: str, width: int, height: int, label: str = "wall", bottom: float | None = None
) -> Path:
    """A LabelMe file with one polygon over the top half (or down to `bottom`) of the frame."""
    import json

    bottom = height / 2 if bottom is None else bottom
    shape = {
        "label": label,
        "points": [[0, 0], [width - 1, 0], [width - 1, bottom], [0, bottom]],
        "shape_type": "polygon",
    }
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(
        json.dumps(
            {"shapes": [shape], "imagePath": f"color/{frame_id}.jpg", "imageWidth": width, "imageHeight": height}
        )
    )
    return path


def test_annotations_folder_makes_keyframes(redkitchen, tmp_path):
    """<recording>/annotations/*.json become keyframes at ingest; an empty (suggested) file does not."""
    source = folder_from_sevenscenes(redkitchen, tmp_path / "kitchen", 4)
    labelme_file(source / "annotations" / "000002.json", "000002", 640, 480)
    (source / "annotations" / "000001.json").write_text('{"shapes": [], "imagePath": "color/000001.jpg"}')
    store = ingest(source, tmp_path / "store")
    classes = load_class_set("paper1")
    assert store.keyframes == ["000002"]
    labels = store.label("000002")
    assert set(np.unique(labels[:200])) == {classes.names.index("wall")} and not labels[300:].any()


@pytest.mark.parametrize("breakage, says", [("unknown_frame", "not among the 3 ingested frames"), ("wrong_size", "")])
def test_bad_annotation_file_stops_ingest_naming_it(redkitchen, tmp_path, breakage, says):
    source = folder_from_sevenscenes(redkitchen, tmp_path / "kitchen", 3)
    frame, width = ("000007", 640) if breakage == "unknown_frame" else ("000001", 320)
    bad = labelme_file(source / "annotations" / f"{frame}.json", frame, width, 480)
    with pytest.raises(InputError) as error:
        ingest(source, tmp_path / "store")
    assert error.value.path == bad and says in str(error.value)
    assert not (tmp_path / "store").exists()

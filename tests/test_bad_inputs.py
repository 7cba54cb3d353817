"""Every bad input the readers refuse, in one registry: each case builds a small broken input,
runs the reader on it, and says which file (or config key) the one error message must name,
which words it must hold, and which output must not be left behind.

The registry is also the source of docs/bad_inputs.md, so the messages there are the ones a
real run prints: regenerate it with

    .venv/bin/python tests/test_bad_inputs.py

(test_docs_table_is_current fails when a message changed and the page was not regenerated).
Cases marked `new=False` were refused before this file existed; their own tests live beside
the reader's other tests, and they are run here too so that the page shows their message.
"""

from __future__ import annotations

import json
import shutil
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np
import pytest

from labelprop.classes import ClassSet
from labelprop.config.compose import ConfigError, compose_config, default_config_dir
from labelprop.datasets.ingest import convert, ingest_sequence
from labelprop.datasets.real import ReadOptions
from labelprop.errors import InputError
from labelprop.io import FrameStore, read_label, write_label, write_uint16
from labelprop.labelme.read import read_labelme
from test_datasets_formats import CLASSES as TINY_CLASSES
from test_datasets_formats import annotation, arrays, png, write_sevenscenes, write_sun3d, write_tum
from test_io import write_store
from test_labelme import CLASSES as PAPER1
from test_labelme import write_json

REPO = Path(__file__).resolve().parents[1]
DOC = REPO / "docs" / "bad_inputs.md"


@dataclass
class Bad:
    """What one case expects: `run()` raises an error whose message holds `names` (the file, or
    for configuration the key) and every word of `words`; `output` (if any) is not left behind."""

    run: Callable[[], object]
    names: str | Path
    words: tuple[str, ...]
    output: Path | None = None
    error: type[Exception] = InputError


@dataclass
class Case:
    title: str
    new: bool
    make: Callable[[Path], Bad]
    reader: str = field(default="")


CASES: dict[str, Case] = {}


def case(title: str, reader: str, new: bool = True):
    """Register a case builder under its function name (the test id)."""

    def register(make: Callable[[Path], Bad]) -> Callable[[Path], Bad]:
        CASES[make.__name__] = Case(title, new, make, reader)
        return make

    return register


def tiny() -> ClassSet:
    return ClassSet.from_dict(TINY_CLASSES)


def ingest(dataset: str, source: Path, out: Path, **options) -> Callable[[], None]:
    return lambda: convert(dataset, source, out, "seq", tiny(), ReadOptions(**options), progress=False)


def sun3d_source(tmp: Path) -> Path:
    colors, depth, poses = arrays(2)
    write_sun3d(tmp / "src", colors, depth, poses, annotation())
    return tmp / "src"


def tum_source(tmp: Path) -> Path:
    colors, depth, poses = arrays(1)
    write_tum(tmp / "src", colors, depth, poses)
    return tmp / "src"


def sevenscenes_source(tmp: Path) -> Path:
    write_sevenscenes(tmp / "src", *arrays())
    return tmp / "src"


def data_lines(path: Path) -> list[str]:
    return [line for line in path.read_text().splitlines() if line and not line.startswith("#")]


def rewrite_json(path: Path, **changes) -> None:
    data = json.loads(path.read_text())
    data.update(changes)
    path.write_text(json.dumps(data))


# --- colour and depth frames -----------------------------------------------------------
@case("truncated JPEG colour frame (SUN3D image/)", "labelprop.io.images.read_color")
def truncated_jpeg(tmp):
    source = sun3d_source(tmp)
    image = sorted((source / "image").iterdir())[1]
    image.write_bytes(image.read_bytes()[:-200])
    return Bad(
        ingest("sun3d", source, tmp / "store", association_tolerance=0.05),
        image,
        ("JPEG is truncated", "copy it again"),
        tmp / "store",
    )


@case("depth frame with no measurement (all zeros, 7-Scenes)", "labelprop.datasets.sevenscenes.read_depth")
def depth_all_zeros(tmp):
    source = sevenscenes_source(tmp)
    depth = source / "frame-000001.depth.png"
    png(depth, np.full((24, 32), 65535, np.uint16))  # 65535 = no measurement in 7-Scenes
    return Bad(
        ingest("sevenscenes", source, tmp / "store"), depth, ("no measurement", "every pixel is 0"), tmp / "store"
    )


@case("colour and depth of different sizes (TUM ingest)", "labelprop.io.images.read_uint16")
def colour_depth_sizes_differ(tmp):
    source = tum_source(tmp)
    depth = source / data_lines(source / "depth.txt")[2].split()[1]
    png(depth, np.full((24, 20), 5000, np.uint16))
    return Bad(
        ingest("tum", source, tmp / "store"), depth, ("image is 20x24, expected 32x24", "one size"), tmp / "store"
    )


@case("colour and depth of different sizes (frame store)", "labelprop.io.FrameStore", new=False)
def store_sizes_differ(tmp):
    write_store(tmp / "seq")
    depth = tmp / "seq" / "depth" / "000002.png"
    write_uint16(depth, np.ones((12, 18), np.uint16))
    return Bad(FrameStore(tmp / "seq").validate, depth, ("image is 18x12, expected 16x12",))


@case("missing depth frame (frame store)", "labelprop.io.FrameStore", new=False)
def missing_depth(tmp):
    write_store(tmp / "seq")
    depth = tmp / "seq" / "depth" / "000001.png"
    depth.unlink()
    return Bad(FrameStore(tmp / "seq").validate, depth, ("file is missing",))


@case("corrupt PNG colour frame (frame store)", "labelprop.io.images.read_color", new=False)
def corrupt_png(tmp):
    write_store(tmp / "seq")
    color = tmp / "seq" / "color" / "000001.png"
    color.write_bytes(color.read_bytes()[:40])
    return Bad(FrameStore(tmp / "seq").validate, color, ("cannot be decoded",))


@case("label id outside the class set", "labelprop.io.images.read_label", new=False)
def label_outside_class_set(tmp):
    path = tmp / "label.png"
    write_label(path, np.full((4, 4), 7, np.uint8))
    return Bad(lambda: read_label(path, n_classes=3), path, ("label id 7", "outside the class set"))


# --- poses and timestamps --------------------------------------------------------------
@case("fewer ground-truth poses than frames (TUM groundtruth.txt)", "labelprop.datasets.tum.plan")
def tum_fewer_poses(tmp):
    source = tum_source(tmp)
    gt = source / "groundtruth.txt"
    gt.write_text("\n".join(data_lines(gt)[:2]) + "\n")
    return Bad(ingest("tum", source, tmp / "store"), gt, ("2 poses for 4 frames", "cut short"), tmp / "store")


@case("fewer pose lines than frames (frame store poses_gt.txt)", "labelprop.io.FrameStore.poses_gt", new=False)
def store_fewer_poses(tmp):
    write_store(tmp / "seq")
    poses = tmp / "seq" / "poses_gt.txt"
    poses.write_text("\n".join(poses.read_text().splitlines()[:-1]) + "\n")
    return Bad(FrameStore(tmp / "seq").poses_gt, poses, ("2 poses for 3 frames",))


@case("repeated timestamp in a pose file (TUM groundtruth.txt)", "labelprop.io.tum_trajectory.read_tum_poses")
def pose_timestamp_repeats(tmp):
    source = tum_source(tmp)
    gt = source / "groundtruth.txt"
    lines = gt.read_text().splitlines()
    gt.write_text("\n".join(lines + [lines[2]]) + "\n")
    return Bad(ingest("tum", source, tmp / "store"), gt, (f"line {len(lines) + 1}", "repeats line 3"), tmp / "store")


@case("repeated timestamp in a frame list (TUM rgb.txt)", "labelprop.datasets.tum.read_list")
def frame_list_timestamp_repeats(tmp):
    source = tum_source(tmp)
    rgb = source / "rgb.txt"
    lines = rgb.read_text().splitlines()
    lines[3] = lines[2].split()[0] + " " + lines[3].split()[1]
    rgb.write_text("\n".join(lines) + "\n")
    return Bad(ingest("tum", source, tmp / "store"), rgb, ("line 4", "repeats line 3", "own time"), tmp / "store")


@case("repeated timestamp in frame file names (SUN3D image/)", "labelprop.datasets.sun3d.list_frames")
def file_name_timestamp_repeats(tmp):
    source = sun3d_source(tmp)
    first = sorted((source / "image").iterdir())[0]
    shutil.copy(first, source / "image" / f"0000099-{first.name.split('-')[1]}")
    return Bad(
        ingest("sun3d", source, tmp / "store", association_tolerance=0.05),
        source / "image",
        (first.name, "same timestamp"),
        tmp / "store",
    )


@case("repeated timestamps (frame store sequence.json)", "labelprop.io.SequenceMeta.validate", new=False)
def store_timestamps_repeat(tmp):
    write_store(tmp / "seq")
    meta = tmp / "seq" / "sequence.json"
    rewrite_json(meta, timestamps=[0.0, 0.0, 1.0])
    return Bad(lambda: FrameStore(tmp / "seq"), meta, ("increase strictly",))


@case("NaN in a pose file", "labelprop.io.tum_trajectory.read_tum_poses", new=False)
def pose_nan(tmp):
    write_store(tmp / "seq")
    poses = tmp / "seq" / "poses_gt.txt"
    lines = poses.read_text().splitlines()
    lines[1] = " ".join(["nan" if i == 1 else v for i, v in enumerate(lines[1].split())])
    poses.write_text("\n".join(lines) + "\n")
    return Bad(FrameStore(tmp / "seq").poses_gt, poses, ("line 2", "NaN"))


@case("pose that is not a rotation (7-Scenes pose.txt)", "labelprop.datasets.sevenscenes.read_pose", new=False)
def pose_not_rigid(tmp):
    source = sevenscenes_source(tmp)
    pose = source / "frame-000002.pose.txt"
    np.savetxt(pose, np.diag([2.0, 1.0, 1.0, 1.0]))
    return Bad(ingest("sevenscenes", source, tmp / "store"), pose, ("not a rotation matrix",), tmp / "store")


# --- cameras ---------------------------------------------------------------------------
@case("NaN in intrinsics (frame store sequence.json)", "labelprop.io.SequenceMeta.validate")
def sequence_json_nan_intrinsics(tmp):
    write_store(tmp / "seq")
    meta = tmp / "seq" / "sequence.json"
    rewrite_json(meta, fx=float("nan"))
    return Bad(lambda: FrameStore(tmp / "seq"), meta, ("intrinsics must be finite", "'fx': nan"))


@case("NaN in intrinsics (SUN3D intrinsics.txt)", "labelprop.datasets.camera_files.read_numbers", new=False)
def camera_file_nan_intrinsics(tmp):
    source = sun3d_source(tmp)
    intrinsics = source / "intrinsics.txt"
    intrinsics.write_text("30 0 16\n0 nan 12\n0 0 1\n")
    return Bad(ingest("sun3d", source, tmp / "store"), intrinsics, ("intrinsics file contains NaN",), tmp / "store")


@case("missing intrinsics file (SUN3D)", "labelprop.datasets.camera_files.read_numbers", new=False)
def camera_file_missing(tmp):
    source = sun3d_source(tmp)
    intrinsics = source / "intrinsics.txt"
    intrinsics.unlink()
    return Bad(ingest("sun3d", source, tmp / "store"), intrinsics, ("intrinsics file is missing",), tmp / "store")


@case("non-positive focal length (frame store sequence.json)", "labelprop.io.SequenceMeta.validate", new=False)
def sequence_json_bad_focal(tmp):
    write_store(tmp / "seq")
    meta = tmp / "seq" / "sequence.json"
    rewrite_json(meta, fx=-1.0)
    return Bad(lambda: FrameStore(tmp / "seq"), meta, ("focal lengths must be positive",))


@case("a folder that is not a frame store", "labelprop.io.SequenceMeta.from_json", new=False)
def not_a_frame_store(tmp):
    return Bad(lambda: FrameStore(tmp), tmp / "sequence.json", ("sequence.json is missing", "ingest the sequence"))


@case("NaN in the configured intrinsics (dataset.intrinsics)", "labelprop.datasets.real.ReadOptions")
def configured_intrinsics_nan(tmp):
    source = sevenscenes_source(tmp)
    return Bad(
        lambda: ingest("sevenscenes", source, tmp / "store", intrinsics=[30.0, float("nan"), 15.5, 11.5])(),
        "dataset.intrinsics",
        ("four finite numbers", "nan"),
        tmp / "store",
        error=ValueError,
    )


# --- sequences and streams -------------------------------------------------------------
@case("experiment names a sequence folder that does not exist", "labelprop.datasets.ingest.source_of")
def sequence_folder_missing(tmp):
    sun3d_source(tmp)
    dataset = {"name": "sun3d", "root": str(tmp), "association_tolerance": 0.05}

    def run():
        return ingest_sequence(
            dataset, {"name": "hotel_typo", "frames": 2}, TINY_CLASSES, tmp / "store", progress=False
        )

    return Bad(run, tmp / "hotel_typo", ("'hotel_typo' has no folder", "it holds src", "sequence name"), tmp / "store")


@case("dataset.root not set for a real dataset", "labelprop.datasets.ingest.source_of", new=False)
def dataset_root_unset(tmp):
    def run():
        return ingest_sequence(
            {"name": "tum", "root": None}, {"name": "x"}, TINY_CLASSES, tmp / "store", progress=False
        )

    return Bad(run, "dataset.root", ("is not set", "dataset.root=/data/tum"), tmp / "store")


@case("colour and depth streams that do not match (TUM depth.txt)", "labelprop.datasets.associate.associate", new=False)
def streams_do_not_match(tmp):
    colors, depth, poses = arrays(1)
    write_tum(tmp / "src", colors, depth, poses, n_depth=2)
    return Bad(
        ingest("tum", tmp / "src", tmp / "store"),
        tmp / "src" / "depth.txt",
        ("2 of 4 colour", "dataset.association_tolerance"),
        tmp / "store",
    )


# --- annotations -----------------------------------------------------------------------
@case("LabelMe polygon with fewer than 3 points", "labelprop.labelme.read_labelme")
def labelme_polygon_two_points(tmp):
    path = write_json(tmp / "000001.json", [{"label": "wall", "points": [[0, 0], [50, 40]], "shape_type": "polygon"}])
    return Bad(
        lambda: read_labelme(path, PAPER1, (160, 120)), path, ("shape 0 ('wall')", "at least 3 points", "found 2")
    )


@case("LabelMe polygon outside the image", "labelprop.labelme.polygons.rasterise", new=False)
def labelme_polygon_outside(tmp):
    path = write_json(tmp / "000001.json", [{"label": "wall", "points": [[0, 0], [500, 0], [5, 5]]}])
    return Bad(lambda: read_labelme(path, PAPER1, (160, 120)), path, ("outside the 160x120 image",))


@case("LabelMe file made for another image size", "labelprop.labelme.read_labelme", new=False)
def labelme_other_size(tmp):
    path = write_json(tmp / "000001.json", [], 320, 240)
    return Bad(lambda: read_labelme(path, PAPER1, (160, 120)), path, ("320x240", "160x120"))


@case(
    "unknown object name (SUN3D annotation, unknown_names=error)",
    "labelprop.labelme.polygons.class_ids",
    new=False,
)
def unknown_object_name(tmp):
    colors, depth, poses = arrays(2)
    write_sun3d(tmp / "src", colors, depth, poses, annotation(name2="spaceship:1"))
    return Bad(
        ingest("sun3d", tmp / "src", tmp / "store", association_tolerance=0.05, unknown_names="error"),
        tmp / "src" / "annotation" / "index.json",
        ("spaceship:1", "config/classes/"),
        tmp / "store",
    )


@case("LabelMe label outside the class set (a misspelling, unknown_names=error)", "labelprop.labelme.read_labelme")
def labelme_misspelt_label(tmp):
    path = write_json(tmp / "000001.json", [{"label": "cabnet", "points": [[0, 0], [50, 0], [50, 40]]}])
    return Bad(
        lambda: read_labelme(path, PAPER1, (160, 120), unknown_names="error"),
        path,
        ("shape 0 'cabnet'", "did you mean cabinet (furniture)", "--classes", "dataset.unknown_names=ignore"),
    )


@case("folder recording without intrinsics", "labelprop.datasets.folder.read_camera")
def folder_without_intrinsics(tmp):
    colors, depth, _ = arrays(1)
    png(tmp / "src" / "color" / "000000.png", colors[0])
    png(tmp / "src" / "depth" / "000000.png", depth[0])
    return Bad(ingest("folder", tmp / "src", tmp / "store"), tmp / "src", ("--intrinsics FX FY CX CY",), tmp / "store")


# --- configuration ---------------------------------------------------------------------
def config_copy(tmp: Path) -> Path:
    shutil.copytree(default_config_dir(), tmp / "config")
    return tmp / "config"


@case("class list with a repeated class name (config/classes/*.yaml)", "labelprop.classes.ClassSet.from_dict")
def class_name_repeats(tmp):
    config = config_copy(tmp)
    path = config / "classes" / "paper1.yaml"
    path.write_text(path.read_text().replace("{name: window,", "{name: wall,"))
    return Bad(
        lambda: compose_config(["experiment=smoke"], config_dir=config),
        path,
        ("class name 'wall' is given twice", "ids 9 and 10"),
        error=ConfigError,
    )


@case("Hydra override of the wrong type", "labelprop.config.compose.compose_config")
def override_wrong_type(tmp):
    return Bad(
        lambda: compose_config(["crf.potts=abc"]),
        "crf.potts",
        ("expected float", "found 'abc' (str)"),
        error=ConfigError,
    )


@case("unknown config key (a typo in an override)", "labelprop.config.compose.compose_config", new=False)
def unknown_config_key(tmp):
    return Bad(
        lambda: compose_config(["dataset.sed=3"]),
        "dataset.sed",
        ("no such key", "did you mean dataset.seed?"),
        error=ConfigError,
    )


@case("a key of the old propagation group (moved to its own group)", "labelprop.config.compose.compose_config")
def moved_config_key(tmp):
    return Bad(
        lambda: compose_config(["propagation.refined.contrast=false"]),
        "propagation.refined.contrast",
        ("moved to projection_refined.contrast", "write projection_refined.contrast instead"),
        error=ConfigError,
    )


@case("a number outside its allowed range (a negative Potts weight)", "labelprop.config.compose.compose_config")
def config_value_out_of_range(tmp):
    return Bad(
        lambda: compose_config(["crf.potts=-1"]),
        "crf.potts",
        ("must be >= 0", "found -1.0"),
        error=ConfigError,
    )


@case("a renamed key (keyframe_ratio, now split_ratio)", "labelprop.config.compose.compose_config")
def renamed_config_key(tmp):
    return Bad(
        lambda: compose_config(["experiment.sweeps.keyframe_ratio=[0.5]"]),
        "experiment.sweeps.keyframe_ratio",
        ("moved to experiment.sweeps.split_ratio", "write experiment.sweeps.split_ratio instead"),
        error=ConfigError,
    )


# --- the tests -------------------------------------------------------------------------
def refusal(name: str, tmp: Path) -> tuple[Bad, str]:
    """Build case `name` in `tmp`, run it, and return it with the message it raised."""
    bad = CASES[name].make(tmp)
    with pytest.raises(bad.error) as info:
        bad.run()
    return bad, str(info.value)


def left_behind(output: Path) -> list[Path]:
    """The output and any temporary of it (atomic writers use '.<name>.*.tmp' beside it)."""
    return [p for p in output.parent.iterdir() if p == output or p.name.startswith(f".{output.name}.")]


@pytest.mark.parametrize("name", list(CASES))
def test_bad_input_is_refused_with_one_message_naming_the_file(name, tmp_path):
    bad, message = refusal(name, tmp_path)
    assert str(bad.names) in message, message
    for word in bad.words:
        assert word in message, (word, message)
    if bad.output is not None:
        assert left_behind(bad.output) == [], message


def test_a_complete_jpeg_with_bytes_after_its_end_still_reads(tmp_path):
    """The truncation check must not refuse JPEGs that some writers pad after the end marker."""
    from labelprop.io import read_color, write_color

    image = np.random.default_rng(0).integers(0, 256, (12, 16, 3), dtype=np.uint8)
    write_color(tmp_path / "a.jpg", image)
    (tmp_path / "a.jpg").write_bytes((tmp_path / "a.jpg").read_bytes() + b"\x00\x00trailer")
    assert read_color(tmp_path / "a.jpg").shape == (12, 16, 3)


# --- docs/bad_inputs.md ----------------------------------------------------------------
def markdown_cell(text: str) -> str:
    """Text as a table cell: '|' would end the cell and '*' start emphasis."""
    return text.replace("|", "\\|").replace("*", "\\*")


def table() -> str:
    """The Markdown page: every case with the message it raises (the case's temporary folder
    written TMP, paths in the project relative to it)."""
    rows = []
    for name, entry in CASES.items():
        with tempfile.TemporaryDirectory() as tmp:
            _, message = refusal(name, Path(tmp))
            message = message.replace(str(Path(tmp).resolve()), "TMP").replace(str(tmp), "TMP")
        message = message.replace(f"{REPO}/", "").replace("\n", "<br>")
        rows.append(
            f"| {markdown_cell(entry.title)} | {'new' if entry.new else 'before'} | "
            f"`{entry.reader}` | {markdown_cell(message)} |"
        )
    return "\n".join(
        [
            "# Bad inputs and their messages",
            "",
            "Every bad input below stops the stage with one error (`labelprop.errors.InputError`, or",
            "`labelprop.config.ConfigError` for configuration) that names the file, or the config key,",
            "and says how to fix it; readers that write (ingest) leave no half-written output.",
            "The messages are the ones real runs print, generated from the cases of",
            "`tests/test_bad_inputs.py` (`TMP` is the temporary folder each case builds its input in):",
            "",
            "    .venv/bin/python tests/test_bad_inputs.py    # rewrites this page",
            "",
            '"new" marks the cases refused since issue 16; "before" the ones refused already.',
            "",
            "| bad input | since | refused by | message |",
            "| --- | --- | --- | --- |",
            *rows,
            "",
        ]
    )


def test_docs_table_is_current():
    assert DOC.is_file(), f"{DOC} is missing: run .venv/bin/python tests/test_bad_inputs.py"
    assert DOC.read_text() == table(), f"{DOC} is out of date: run .venv/bin/python tests/test_bad_inputs.py"


if __name__ == "__main__":
    from labelprop.io import atomic_write_text

    atomic_write_text(DOC, table())
    print(f"wrote {DOC} ({len(CASES)} cases)", file=sys.stderr)

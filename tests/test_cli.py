"""The `labelprop` command as a new user meets it: --help everywhere, clear one-line errors, and
(workflow-marked) ingest -> suggest -> annotate -> run -> review -> export on real 7-Scenes frames."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest
from plyfile import PlyData

from labelprop.classes import load_class_set
from labelprop.cli.__main__ import main, parser
from labelprop.cli.project import Project
from labelprop.io import FrameStore, read_label
from labelprop.io.propagated import PropagatedLabels
from labelprop.labelme.read import read_labelme
from test_folder_format import folder_from_sample, folder_from_sevenscenes, shared

COMMANDS = ["ingest", "suggest", "run", "review", "export"]


@pytest.mark.parametrize("command", COMMANDS)
def test_every_subcommand_has_help(command, capsys):
    with pytest.raises(SystemExit) as done:
        parser().parse_args([command, "--help"])
    assert done.value.code == 0 and "usage: labelprop" in capsys.readouterr().out


@pytest.mark.parametrize("remove, named", [("depth", "depth"), ("intrinsics.txt", "kitchen")])
def test_a_folder_missing_depth_or_intrinsics_says_what_to_do(redkitchen, tmp_path, capsys, remove, named):
    source = folder_from_sevenscenes(redkitchen, tmp_path / "kitchen", 2)
    shutil.rmtree(source / remove) if (source / remove).is_dir() else (source / remove).unlink()
    assert main(["-C", str(tmp_path), "ingest", "folder", str(source), "kitchen"]) == 2
    error = capsys.readouterr().err.strip().splitlines()[-1]
    assert error.startswith("labelprop ingest: error: ") and f"{named}:" in error
    assert ("depth folder is missing" if remove == "depth" else "no intrinsics.json or intrinsics.txt") in error


def test_commands_on_a_sequence_never_ingested_say_to_ingest(tmp_path, capsys):
    assert main(["-C", str(tmp_path), "suggest", "nothing", "--budget", "2"]) == 2
    assert "labelprop ingest folder" in capsys.readouterr().err


def test_sample_with_open3d_intrinsics_ingests_and_writes_its_experiment(tmp_path, capsys):
    source = folder_from_sample(shared("format-samples", "rgbd"), tmp_path / "living")
    assert main(["-C", str(tmp_path), "ingest", "folder", str(source), "living"]) == 0
    experiment = (tmp_path / "results" / "config" / "experiment" / "living.yaml").read_text()
    assert "override /poses: odometry" in experiment  # no poses.txt: the workflow estimates them
    assert FrameStore(tmp_path / "results" / "data" / "folder" / "living").intrinsics.fx == 525.0


def annotate(path, classes=("wall", "table")) -> None:
    """What a person does in LabelMe: draw polygons on the frame and save."""
    document = json.loads(path.read_text())
    w, h = document["imageWidth"], document["imageHeight"]
    document["shapes"] = [
        {"label": classes[0], "points": [[0, 0], [w - 1, 0], [w - 1, h / 2], [0, h / 2]], "shape_type": "polygon"},
        {
            "label": classes[1],
            "points": [[0, h / 2], [w - 1, h / 2], [w - 1, h - 1], [0, h - 1]],
            "shape_type": "polygon",
        },
    ]
    path.write_text(json.dumps(document))


@pytest.mark.workflow
def test_own_video_from_ingest_to_export(redkitchen, tmp_path, capsys):
    source = folder_from_sevenscenes(redkitchen, tmp_path / "rec", 60)
    cli = ["-C", str(tmp_path)]
    assert main([*cli, "ingest", "folder", str(source), "kitchen", "--stride", "4"]) == 0
    assert main([*cli, "suggest", "kitchen", "--budget", "2"]) == 0
    folder = tmp_path / "results" / "annotations" / "kitchen"
    suggested = sorted(folder.glob("*.json"))
    assert len(suggested) == 2
    annotate(suggested[0])
    kept = suggested[0].read_text()
    assert main([*cli, "suggest", "kitchen", "--budget", "1"]) == 0  # existing files are kept
    assert suggested[0].read_text() == kept and len(list(folder.glob("*.json"))) == 3
    assert main([*cli, "run", "kitchen", "-j", "1", "superpixels.work_scale=0.25"]) == 0
    store = FrameStore(tmp_path / "results" / "data" / "folder" / "kitchen")
    assert store.keyframes == [suggested[0].stem]
    page = tmp_path / "results" / "viewer" / "kitchen" / "index.html"
    assert page.is_file() and page.stat().st_size > 50_000
    for kind in ("png", "labelme", "ply"):
        assert main([*cli, "export", "kitchen", "--format", kind]) == 0
    export = tmp_path / "results" / "export" / "kitchen"
    assert len(list((export / "png" / "labels").glob("*.png"))) == len(store.frame_ids)
    assert [c["name"] for c in json.loads((export / "png" / "classes.json").read_text())["classes"]] == list(
        load_class_set("paper1").names
    )
    frame_id, labels = read_labelme(export / "labelme" / f"{store.frame_ids[-1]}.json", load_class_set("paper1"))
    assert frame_id == store.frame_ids[-1] and np.count_nonzero(labels) > 0
    document = json.loads((export / "labelme" / f"{frame_id}.json").read_text())
    assert (folder / document["imagePath"]).resolve() == store.color_path(frame_id).resolve()  # where they go
    vertex = PlyData.read(str(export / "kitchen.ply"))["vertex"]
    assert len(vertex) > 100 and 0 < vertex["label"].max() < len(load_class_set("paper1"))
    # an override on the command line: the filled guess instead of 0 where no keyframe reaches
    project = Project("kitchen", tmp_path)
    run = PropagatedLabels(project.propagated(project.config()), store.size)
    propagated = [f for f in run.frames if f not in store.keyframes]  # keyframes export their annotation
    masked = {f: read_label(export / "png" / "labels" / f"{f}.png") for f in propagated}
    assert main([*cli, "export", "kitchen", "--format", "png", "user_labels.unseen=fill"]) == 0
    for frame_id in propagated:
        filled = read_label(export / "png" / "labels" / f"{frame_id}.png")
        assert np.array_equal(filled, run.labels(frame_id))
        assert np.array_equal(masked[frame_id], np.where(run.evidence(frame_id), filled, 0))


def test_reingest_keeps_imported_annotations(redkitchen, tmp_path):
    """The LabelMe files are the record of the keyframes: when the workflow ingests the store again
    (forced, or after a code change) the annotations `labelprop run` imported are still there."""
    from labelprop.cli.project import Project
    from labelprop.cli.run import import_annotations
    from labelprop.datasets.ingest import ingest_sequence
    from labelprop.labelme.annotation_folder import write_stubs

    source = folder_from_sevenscenes(redkitchen, tmp_path / "rec", 4)
    assert main(["-C", str(tmp_path), "ingest", "folder", str(source), "kitchen"]) == 0
    project = Project("kitchen", tmp_path)
    config = project.config()
    store = FrameStore(project.store(config))
    annotate(write_stubs(store, project.annotations, ["000002"])[0])
    imported = import_annotations(project, config)
    assert imported.keyframes == ["000002"]
    before = imported.label("000002")
    spec = config["experiment"]["propagation_sequences"][0]
    ingest_sequence(
        config["dataset"], spec, config["classes"]["propagation"], store.root, progress=False
    )  # the ingest rule
    again = FrameStore(store.root)
    assert again.keyframes == ["000002"] and np.array_equal(again.label("000002"), before) and before.any()
    assert not (source / "annotations").exists()  # the recording itself is left as it was


def test_run_gives_a_project_ingested_as_one_link_its_annotations_folder(redkitchen, tmp_path):
    from labelprop.cli.project import Project
    from labelprop.cli.run import import_annotations
    from labelprop.labelme.annotation_folder import write_stubs

    source = folder_from_sevenscenes(redkitchen, tmp_path / "rec", 3)
    assert main(["-C", str(tmp_path), "ingest", "folder", str(source), "kitchen"]) == 0
    project = Project("kitchen", tmp_path)
    shutil.rmtree(project.source_link)
    project.source_link.symlink_to(source)  # as the first version of `labelprop ingest` left it
    config = project.config()
    annotate(write_stubs(FrameStore(project.store(config)), project.annotations, ["000001"])[0])
    import_annotations(project, config)
    assert (project.source_link / "annotations" / "000001.json").is_file() and not project.source_link.is_symlink()


def test_png_and_ply_exports_say_which_id_is_which_class(synthetic_store, tmp_path):
    """classes.json and the PNGs' palette give every id its name and colour, an annotation outranks
    a run's labels of its frame, and the PLY carries each voxel's class id beside its class colour."""
    from PIL import Image

    from labelprop.cli.export import export_ply, export_png
    from labelprop.config.mapping import MappingFeaturesConfig
    from labelprop.io.propagated import PropagatedLabels, write_run
    from test_labelme import CLASSES as classes

    store = synthetic_store
    held_out = store.keyframes[0]  # in the run too, labelled there with a class the scene does not have
    absent = max(set(range(1, len(classes))) - {int(c) for f in store.frame_ids for c in np.unique(store.gt(f))})
    frames = [f for f in store.frame_ids if f not in store.keyframes[1:]]
    write_run(
        tmp_path / "run",
        {},
        classes.palette,
        frames,
        lambda f: (np.full_like(store.gt(f), absent) if f == held_out else store.gt(f), np.ones(store.size[::-1]), {}),
        False,
    )
    propagated = PropagatedLabels(tmp_path / "run", store.size)
    assert export_png(store, propagated, classes, tmp_path / "png") == len(store.frame_ids)
    table = json.loads((tmp_path / "png" / "classes.json").read_text())
    assert table["class_set"] == classes.name
    assert [(c["id"], c["name"], tuple(c["color"])) for c in table["classes"]] == [
        (i, name, color) for i, (name, color) in enumerate(zip(classes.names, classes.colors))
    ]
    colours = [channel for c in table["classes"] for channel in c["color"]]
    for frame_id in store.frame_ids:
        image = Image.open(tmp_path / "png" / "labels" / f"{frame_id}.png")
        assert image.mode == "P" and image.getpalette()[: len(colours)] == colours
        expected = store.label(frame_id) if frame_id in store.keyframes else store.gt(frame_id)
        assert np.array_equal(np.asarray(image), expected)
    assert sorted(p.stem for p in (tmp_path / "png" / "confidence").iterdir()) == sorted(
        f for f in frames if f != held_out
    )
    ply = tmp_path / "x.ply"
    voxels = export_ply(store, propagated, classes, store.poses_gt(), ply, 0.05, 1, MappingFeaturesConfig())
    data = PlyData.read(str(ply))
    vertex = data["vertex"]
    assert len(vertex) == voxels > 100 and vertex["label"].max() < len(classes)
    assert absent not in vertex["label"]  # the held-out keyframe fuses its annotation, not the run's labels
    rgb = np.stack([vertex[c] for c in ("red", "green", "blue")], 1)
    np.testing.assert_array_equal(rgb, np.asarray(classes.colors, np.uint8)[vertex["label"]])
    assert data.comments == [f"label {i} {name}" for i, name in enumerate(classes.names)]

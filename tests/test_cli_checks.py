"""What `labelprop` checks before it changes anything, on real 7-Scenes frames: class names
before `run` imports or runs anything, a dry run that lists the imports and the jobs they
trigger and writes nothing, and an ingest that fails leaving the working folder as it was."""

from __future__ import annotations

import hashlib
import html
import json
import re

import pytest
import yaml

from labelprop.calibration.sequence_fit import read_sequence_calibration
from labelprop.classes import ClassSet, load_class_set
from labelprop.cli.__main__ import main
from labelprop.cli.project import Project
from labelprop.cli.run import import_annotations
from labelprop.config.compose import default_config_dir
from labelprop.io import FrameStore
from labelprop.io.propagated import PropagatedLabels
from labelprop.labelme.annotation_folder import write_stubs
from labelprop.labelme.polygons import did_you_mean
from test_cli import annotate
from test_folder_format import folder_from_sevenscenes

FAST = ["superpixels.work_scale=0.25"]  # a few seconds of superpixels per frame less
PAPER1 = load_class_set("paper1")


def ingested(redkitchen, tmp_path, frames: int = 3, *options: str) -> Project:
    source = folder_from_sevenscenes(redkitchen, tmp_path / "rec", frames)
    assert main(["-C", str(tmp_path), "ingest", "folder", str(source), "kitchen", *options]) == 0
    return Project("kitchen", tmp_path)


def snapshot(folder) -> dict:
    """Every file under `folder` with its bytes' digest and time, and the folder's own time (what
    Snakemake reads of a store it did not write)."""
    files = {
        str(p.relative_to(folder)): (hashlib.md5(p.read_bytes()).hexdigest(), p.stat().st_mtime_ns)
        for p in sorted(folder.rglob("*"))
        if p.is_file()
    }
    return {"files": files, "mtime": folder.stat().st_mtime_ns}


def test_nearest_names_of_a_misspelling():
    assert did_you_mean("cabnet", PAPER1).startswith(" (did you mean cabinet (furniture)")
    assert did_you_mean("flor", PAPER1).startswith(" (did you mean floor ")
    assert did_you_mean("Chiar:2", PAPER1) == " (did you mean chair?)"
    assert did_you_mean("spaceship", PAPER1) == ""


def test_a_misspelt_class_name_stops_run_before_anything(redkitchen, tmp_path, capsys):
    project = ingested(redkitchen, tmp_path)
    store = FrameStore(project.store(project.config()))
    misspelt, fine = write_stubs(store, project.annotations, ["000000", "000002"])
    annotate(misspelt, ("cabnet", "flor"))
    annotate(fine)
    before = snapshot(store.root)
    capsys.readouterr()
    assert main(["-C", str(tmp_path), "run", "kitchen"]) == 2
    error = capsys.readouterr().err
    assert error.startswith("labelprop run: error: 2 shape label(s) name no class of class set 'paper1'")
    assert f"{misspelt}: shape 0 'cabnet' (did you mean cabinet" in error
    assert f"{misspelt}: shape 1 'flor' (did you mean floor" in error
    assert str(fine) not in error and "dataset.unknown_names=ignore" in error and "--classes" in error
    assert snapshot(store.root) == before  # nothing imported, not even the well-named file
    assert not (tmp_path / ".snakemake").exists() and not (tmp_path / "results" / "logs").exists()  # no job


def test_unknown_names_pass_when_left_out_on_purpose(redkitchen, tmp_path):
    """dataset.unknown_names=ignore, or a class set of one's own that lists the names, lets a name
    outside the shipped class set through; the ignored shapes are unlabelled (0)."""
    project = ingested(redkitchen, tmp_path)
    config = project.config(["dataset.unknown_names=ignore"])
    annotate(write_stubs(FrameStore(project.store(config)), project.annotations, ["000001"])[0], ("cabnet", "wall"))
    store = import_annotations(project, config)
    labels = store.label("000001")
    assert store.keyframes == ["000001"] and labels[0, 0] == 0 and labels[-1, 0] == PAPER1.id_of("wall")

    own = yaml.safe_load((default_config_dir() / "classes" / "paper1.yaml").read_text())
    own["name"] = "kitchen_classes"
    own["classes"][5]["raw"].append("cabnet")  # furniture
    (tmp_path / "kitchen_classes.yaml").write_text(yaml.safe_dump(own))
    ingest = ["-C", str(tmp_path), "ingest", "folder", str(tmp_path / "rec"), "kitchen"]
    assert main([*ingest, "--classes", str(tmp_path / "kitchen_classes.yaml")]) == 0
    assert project.class_set_file("kitchen_classes").is_file()
    again = FrameStore(project.store(project.config()))  # the ingest read the annotation under the new names
    assert again.meta.class_set == "kitchen_classes"
    assert again.label("000001")[0, 0] == ClassSet.from_dict(own).id_of("cabinet")


def rules_run(output: str) -> set[str]:
    """The rules of the jobs Snakemake ran, from its job announcements ("rule split:")."""
    return set(re.findall(r"^(?:local)?rule (\w+):$", output, re.MULTILINE))


@pytest.mark.workflow
def test_one_more_annotation_plans_and_reruns_only_the_jobs_that_read_labels(redkitchen, tmp_path, capfd):
    """Annotations are their own input: after a new LabelMe file the dry run lists the split, the
    two keyframe stretches the new keyframe cuts and their gathering, changing nothing, and the
    run runs exactly those, never the ingest, superpixels or poses, which read the frames only,
    nor the stretch before the first keyframe, whose keyframe is unchanged."""
    project = ingested(redkitchen, tmp_path, 60)
    cli = ["-C", str(tmp_path)]
    config = project.config(FAST)
    store = FrameStore(project.store(config))
    first, second = write_stubs(store, project.annotations, ["000010", "000040"])
    annotate(first)
    assert main([*cli, "run", "kitchen", "-j", "2", *FAST]) == 0
    ran = capfd.readouterr().err
    assert {"split", "propagate_stretch", "propagate_projection", "superpixels", "poses_gt"} <= rules_run(ran)
    page = project.viewer / "index.html"
    assert "not a probability: 0 held-out keyframe(s)" in page.read_text()  # one keyframe: nothing to fit
    stretches = project.stretches(config)
    assert sorted(p.name for p in stretches.iterdir()) == ["000010--end", "start--000010"]
    untouched = {p.name: p.stat().st_mtime_ns for p in (stretches / "start--000010").rglob("*")}
    whole = PropagatedLabels(project.propagated(config))
    assert len(whole.frames) == 59 and whole.manifest["propagation_keyframes"] == ["000010"]
    annotate(second)
    before = snapshot(store.root), project.keyframe_record(config).read_text()
    assert main([*cli, "run", "kitchen", "-n", *FAST]) == 0
    out = capfd.readouterr().out
    assert "would import 1 annotated frames" in out and f"000040  {second}  (2 shapes: table, wall)" in out
    assert str(first) not in out
    lines = out.splitlines()
    start = next(n for n, line in enumerate(lines) if "the workflow would run" in line)
    listed = [line.split() for line in lines[start + 1 :] if line.startswith("  ")]
    assert sorted(row[0] for row in listed) == [
        "propagate_projection",
        "propagate_stretch",
        "propagate_stretch",
        "sequence_calibration",
        "split",
    ]
    assert {row[1].rsplit("/", 1)[-1] for row in listed if row[0] == "propagate_stretch"} == {
        "000010--000040",
        "000040--end",
    }
    assert (snapshot(store.root), project.keyframe_record(config).read_text()) == before
    assert main([*cli, "run", "kitchen", "-j", "2", *FAST]) == 0
    ran = capfd.readouterr().err
    assert rules_run(ran) == {row[0] for row in listed}  # Snakemake's own job list
    assert len(re.findall(r"^(?:local)?rule propagate_stretch:$", ran, re.MULTILINE)) == 2
    assert FrameStore(store.root).keyframes == ["000010", "000040"]
    assert sorted(p.name for p in stretches.iterdir()) == ["000010--000040", "000040--end", "start--000010"]
    assert {p.name: p.stat().st_mtime_ns for p in (stretches / "start--000010").rglob("*")} == untouched
    gathered = PropagatedLabels(project.propagated(config))
    assert len(gathered.frames) == 58 and gathered.manifest["propagation_keyframes"] == ["000010", "000040"]
    assert gathered.manifest["frames"]["000005"] == {**whole.manifest["frames"]["000005"]}  # kept as it was
    calibration = read_sequence_calibration(project.calibration(config))
    assert calibration.keyframes == ["000010", "000040"] and calibration.fitted  # each from the other
    ece = (
        f"leave one keyframe out): {100 * calibration.ece_calibrated:.1f} %, against {100 * calibration.ece_raw:.1f} %"
    )
    assert ece in html.unescape(page.read_text())  # the review page prints the held-out error


def test_a_deleted_labelme_file_removes_its_keyframe_and_renews_the_record(redkitchen, tmp_path):
    project = ingested(redkitchen, tmp_path, 3)
    config = project.config()
    store = FrameStore(project.store(config))
    files = write_stubs(store, project.annotations, ["000000", "000002"])
    for path in files:
        annotate(path)
    import_annotations(project, config)
    record = project.keyframe_record(config)
    written = record.read_text()
    assert list(json.loads(written)["keyframes"]) == ["000000", "000002"]
    stamp = record.stat().st_mtime_ns
    import_annotations(project, config)
    assert record.stat().st_mtime_ns == stamp  # nothing changed: its readers stay up to date
    files[1].unlink()
    again = import_annotations(project, config)
    assert again.keyframes == ["000000"] and not (store.root / "labels" / "000002.png").exists()
    assert list(json.loads(record.read_text())["keyframes"]) == ["000000"]


@pytest.mark.parametrize("broken", ["intrinsics", "depth file"])
def test_a_failed_ingest_leaves_nothing_and_names_the_users_file_and_option(redkitchen, tmp_path, capsys, broken):
    source = folder_from_sevenscenes(redkitchen, tmp_path / "rec", 3)
    if broken == "intrinsics":
        (source / "intrinsics.txt").unlink()
        named, words = source, "--intrinsics FX FY CX CY"
    else:
        (source / "depth" / "000001.png").write_bytes(b"not a png")
        named, words = source / "depth" / "000001.png", "cannot be decoded"
    work = tmp_path / "work"
    assert main(["-C", str(work), "ingest", "folder", str(source), "kitchen"]) == 2
    error = capsys.readouterr().err.strip().splitlines()[-1]
    assert error.startswith(f"labelprop ingest: error: {named}: ") and words in error and "sources" not in error
    assert not work.exists()  # no experiment, no sources/ links, no annotations/ folder, no store


def test_a_failed_reingest_leaves_the_project_as_it_was(redkitchen, tmp_path, capsys):
    project = ingested(redkitchen, tmp_path, 3)
    annotate(write_stubs(FrameStore(project.store(project.config())), project.annotations, ["000001"])[0])
    broken = folder_from_sevenscenes(redkitchen, tmp_path / "broken", 3)
    (broken / "depth" / "000002.png").unlink()
    before = tree(project.results)
    assert main(["-C", str(tmp_path), "ingest", "folder", str(broken), "kitchen", "--stride", "2"]) == 2
    assert f"error: {broken / 'depth' / '000002.png'}: depth frame is missing" in capsys.readouterr().err
    assert tree(project.results) == before  # the experiment, the links to the first recording, the store


def tree(folder) -> dict:
    """Every file's bytes and every link's target under `folder`."""
    return {
        p: p.readlink() if p.is_symlink() else p.read_bytes()
        for p in sorted(folder.rglob("*"))
        if p.is_symlink() or p.is_file()
    }


def test_class_set_and_numbers_are_checked_before_anything_is_written(redkitchen, tmp_path, capsys):
    source = folder_from_sevenscenes(redkitchen, tmp_path / "rec", 2)
    work = tmp_path / "work"
    assert main(["-C", str(work), "ingest", "folder", str(source), "kitchen", "--classes", "paper2"]) == 2
    assert "--classes paper2: no class set of that name (nyu12, paper1)" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["-C", str(work), "ingest", "folder", str(source), "kitchen", "--depth-scale", "0"])
    assert "argument --depth-scale: must be > 0" in capsys.readouterr().err
    (tmp_path / "mine.yaml").write_text(json.dumps({"name": "paper1", "classes": []}))
    assert (
        main(["-C", str(work), "ingest", "folder", str(source), "kitchen", "--classes", str(tmp_path / "mine.yaml")])
        == 2
    )
    assert "is one the project ships" in capsys.readouterr().err
    assert not work.exists()


def test_unknown_names_stop_the_workflows_ingest_too(redkitchen, tmp_path):
    """The experiment `labelprop ingest` writes sets dataset.unknown_names=error, so the workflow's
    ingest rule (which reads the annotations whenever it writes the store again) stops as `run` does."""
    from labelprop.datasets.ingest import ingest_sequence
    from labelprop.errors import InputError

    project = ingested(redkitchen, tmp_path, 2)
    config = project.config()
    assert config["dataset"]["unknown_names"] == "error"
    annotate(write_stubs(FrameStore(project.store(config)), project.annotations, ["000001"])[0], ("wal", "table"))
    spec = config["experiment"]["propagation_sequences"][0]
    with pytest.raises(InputError, match="shape 0 'wal' \\(did you mean wall\\?\\)"):
        ingest_sequence(config["dataset"], spec, config["classes"]["propagation"], tmp_path / "store", progress=False)
    assert not (tmp_path / "store").exists() and FrameStore(project.store(config)).keyframes == []

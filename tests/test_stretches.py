"""Keyframe stretches: which frames each one holds, and a sequence propagated stretch by stretch
and gathered gives the very files one job over the whole sequence writes."""

import json

import pytest

from labelprop.classes import ClassSet
from labelprop.config.compose import compose_config
from labelprop.errors import InputError
from labelprop.io.superpixel_files import read_superpixels
from labelprop.propagation.config_groups import method_settings
from labelprop.propagation.keyframes import propagation_sources, scored_frames
from labelprop.propagation.propagate import propagate_projection
from labelprop.propagation.stretches import (
    Stretch,
    gather_stretches,
    keyframe_stretches,
    planned_stretches,
    remove_stale_stretches,
    stretch_frames,
)
from labelprop.split import split_keyframes
from labelprop.superpixels.segment_sequence import segment_sequence

IDS = [f"{i:03d}" for i in range(10)]


def test_stretches_of_keyframes_hold_every_frame_once_with_its_sources():
    found = keyframe_stretches(IDS, ["007", "002", "003"])
    assert [s.name for s in found] == ["start--002", "003--007", "007--end"]  # 002 and 003 hold nothing between
    frames = {s.name: stretch_frames(IDS, s) for s in found}
    assert frames == {"start--002": ["000", "001"], "003--007": ["004", "005", "006"], "007--end": ["008", "009"]}
    sources = propagation_sources(IDS, ["002", "003", "007"])
    for stretch in found:  # each stretch's frames read exactly its bounds
        assert all(sources[f] == stretch.bounds for f in frames[stretch.name])
    assert keyframe_stretches(IDS, ["000", "009"]) == [Stretch("000", "009")]
    assert keyframe_stretches(IDS, []) == []


def test_stretch_names_round_trip_and_bad_ones_are_refused():
    for stretch in (Stretch(None, "002"), Stretch("002", "007"), Stretch("007", None)):
        assert Stretch.parse(stretch.name) == stretch
    for bad in ("002", "--007", "002--", "a--b--c"):
        with pytest.raises(ValueError, match="a stretch is named"):
            Stretch.parse(bad)
    with pytest.raises(ValueError, match="cannot name a stretch"):
        keyframe_stretches(["a--b", "c"], ["a--b"])
    with pytest.raises(ValueError, match="not a frame"):
        keyframe_stretches(IDS, ["100"])


def test_planned_stretches_follow_the_split_and_the_keyframes_a_dry_run_plans(synthetic_store):
    split = split_keyframes(synthetic_store.keyframes, 0.999, 0, synthetic_store.name)
    stretches, evaluate = planned_stretches(synthetic_store.root, 0.999, 0)
    assert stretches == keyframe_stretches(synthetic_store.frame_ids, split["propagate"]) and evaluate == []
    one = synthetic_store.keyframes[1]
    stretches, _ = planned_stretches(synthetic_store.root, 0.999, 0, keyframes=[one])
    assert [s.bounds for s in stretches] == [[one], [one]]


@pytest.fixture(scope="module")
def whole_and_stretches(synthetic_store, tmp_path_factory):
    """The refined decode over the whole sequence, and the same run stretch by stretch."""
    config = compose_config(["experiment=smoke"])
    root = tmp_path_factory.mktemp("stretches")
    segment_sequence(synthetic_store, config["superpixels"], root / "sp", progress=False)
    superpixels = read_superpixels(root / "sp", synthetic_store.size)
    split = split_keyframes(synthetic_store.keyframes, 0.75, 0, synthetic_store.name)
    palette = ClassSet.from_dict(config["classes"]["propagation"]).palette
    settings = method_settings(config, "projection_refined")
    ids, poses = synthetic_store.frame_ids, synthetic_store.poses_gt()
    info = {"method": "projection_refined", "variant": "v"}

    def run(propagate, targets, out):
        propagate_projection(
            synthetic_store, propagate, poses, superpixels, settings, palette, out, info=info,
            progress=False, targets=targets, method="projection_refined",
        )  # fmt: skip

    run(split["propagate"], scored_frames(ids, split["propagate"], split["evaluate"], 2), root / "whole")
    folders = []
    for stretch in keyframe_stretches(ids, split["propagate"]):
        inside = set(stretch_frames(ids, stretch))
        targets = [f for f in scored_frames(ids, stretch.bounds, split["evaluate"], 2) if f in inside]
        run(stretch.bounds, targets, root / "parts" / stretch.name)
        folders.append(root / "parts" / stretch.name)
    return root, split, folders


def without_seconds(manifest_path):
    manifest = json.loads(manifest_path.read_text())
    for details in manifest["frames"].values():
        details.pop("seconds")
    return manifest


def test_gathered_stretches_are_the_files_of_one_job_over_the_sequence(synthetic_store, whole_and_stretches, tmp_path):
    root, split, folders = whole_and_stretches
    assert len(folders) >= 2 and split["evaluate"]  # cut, with an evaluation keyframe inside a stretch
    gather_stretches(reversed(folders), tmp_path / "gathered", synthetic_store.frame_ids, split["propagate"])
    whole, gathered = root / "whole", tmp_path / "gathered"
    images = sorted(str(p.relative_to(whole)) for p in whole.rglob("*.png"))
    assert images and images == sorted(str(p.relative_to(gathered)) for p in gathered.rglob("*.png"))
    assert all((whole / name).read_bytes() == (gathered / name).read_bytes() for name in images)
    assert without_seconds(whole / "manifest.json") == without_seconds(gathered / "manifest.json")
    assert list(json.loads((gathered / "manifest.json").read_text())["frames"]) == list(
        json.loads((whole / "manifest.json").read_text())["frames"]
    )  # in sequence order, as the whole run lists them


def test_gather_refuses_stretches_that_overlap_or_disagree(synthetic_store, whole_and_stretches, tmp_path):
    _, split, folders = whole_and_stretches
    with pytest.raises(InputError, match="is in two stretches"):
        gather_stretches([folders[0], folders[0]], tmp_path / "twice", synthetic_store.frame_ids, split["propagate"])
    other = tmp_path / "other"
    other.mkdir()
    manifest = json.loads((folders[1] / "manifest.json").read_text())
    (other / "manifest.json").write_text(json.dumps({**manifest, "params": {"crf": "edited"}}))
    with pytest.raises(InputError, match="differ in method, variant or settings"):
        gather_stretches([folders[0], other], tmp_path / "mixed", synthetic_store.frame_ids, split["propagate"])
    assert not (tmp_path / "twice").exists() and not (tmp_path / "mixed").exists()  # nothing half-written


def test_stale_stretches_are_removed_and_kept_ones_stay(tmp_path):
    for name in ("start--002", "002--007", "002--005", "notes"):
        (tmp_path / name).mkdir()
    assert remove_stale_stretches(tmp_path, [tmp_path / "start--002", tmp_path / "002--005"]) == ["002--007"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["002--005", "notes", "start--002"]

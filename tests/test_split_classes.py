"""Keyframe split rule and class-set mapping."""

import pytest

from labelprop.classes import ClassSet, normalise_name
from labelprop.config.compose import compose_config
from labelprop.errors import InputError
from labelprop.paper_numbers import PAPER1_TABLE1
from labelprop.split import propagation_count, split_keyframes


def test_split_rule_reproduces_every_row_of_paper_table1():
    for _frames, kf_all, kf_prop, kf_eval in PAPER1_TABLE1.values():
        assert propagation_count(kf_all, 0.75) == kf_prop
        assert kf_all - propagation_count(kf_all, 0.75) == kf_eval


def test_split_is_seeded_and_keeps_the_ends_for_propagation():
    keyframes = [f"{i:06d}" for i in range(0, 100, 5)]
    a = split_keyframes(keyframes, 0.75, 0, "hotel-umd")
    assert a == split_keyframes(keyframes, 0.75, 0, "hotel-umd")
    assert a != split_keyframes(keyframes, 0.75, 1, "hotel-umd")
    assert len(a["propagate"]) == 15 and len(a["evaluate"]) == 5
    assert a["propagate"][0] == keyframes[0] and a["propagate"][-1] == keyframes[-1]
    assert sorted(a["propagate"] + a["evaluate"]) == keyframes


def test_split_of_a_single_keyframe_propagates_it():
    assert split_keyframes(["000003"], 0.75, 0, "s")["propagate"] == ["000003"]
    with pytest.raises(ValueError, match="no annotated keyframes"):
        split_keyframes([], 0.75, 0, "s")


def test_class_sets_map_raw_names_with_instance_suffixes():
    config = compose_config(["experiment=smoke"])
    paper1 = ClassSet.from_dict(config["classes"]["propagation"])
    nyu = ClassSet.from_dict(config["classes"]["mapping"])
    assert len(paper1) == 11 and len(nyu) == 13
    assert paper1.names[paper1.id_of("Chair:3")] == "chair"
    assert paper1.names[paper1.id_of("pillow")] == "objects"
    assert nyu.names[nyu.id_of("pillow")] == "unknown"
    assert nyu.names[nyu.id_of("blinds")] == "blinds" and paper1.names[paper1.id_of("blinds")] == "window"
    assert normalise_name(" Kitchen Cabinet 12 ") == "kitchen cabinet"
    with pytest.raises(InputError, match="'spaceship' is not in class set 'paper1'"):
        paper1.id_of("spaceship", where="annotation/index.json")


def test_evaluation_only_frames_always_evaluate_and_sit_between_keyframes():
    from labelprop.datasets.generate import evaluation_frame_indices, keyframe_indices

    grid = keyframe_indices(100, 4)
    extra = evaluation_frame_indices(100, grid, 4, seed=3)
    assert len(extra) == 4 and not set(extra) & set(grid) and all(grid[0] < i < grid[-1] for i in extra)
    # one per quarter of the sequence, reproducibly
    assert [i * 4 // 100 for i in extra] == [0, 1, 2, 3] and extra == evaluation_frame_indices(100, grid, 4, seed=3)
    assert evaluation_frame_indices(100, grid, 0, seed=3) == []
    names = [f"{i:06d}" for i in sorted(grid + extra)]
    held_out = [f"{i:06d}" for i in extra]
    for ratio in (0.75, 0.5):
        split = split_keyframes(names, ratio, 0, "seq", held_out)
        assert set(held_out) <= set(split["evaluate"]) and split["evaluation_only"] == held_out
        assert not set(held_out) & set(split["propagate"])
        assert len(split["propagate"]) == propagation_count(4, ratio)  # the grid alone is split by the ratio


def test_docs_table_of_nyu40_classes_matches_the_class_set():
    """docs/classes.md lists all 40 NYU-40 classes once, each with the class the config gives it."""
    from pathlib import Path

    import yaml

    root = Path(__file__).resolve().parents[1]
    classes = ClassSet.from_dict(yaml.safe_load((root / "config" / "classes" / "nyu12.yaml").read_text()))
    rows = [
        line.split("|")[1:-1]
        for line in (root / "docs" / "classes.md").read_text().splitlines()
        if line.startswith("| ") and line.split("|")[1].strip().isdigit()
    ]
    assert [int(r[0]) for r in rows] == list(range(1, 41))
    for _, name, target, reason in rows:
        assert classes.names[classes.id_of(name.strip())] == target.strip(), name
        assert reason.strip()
    assert len(classes) == 13 and classes.names[0] == "unknown"

"""Keyframe split rule and class-set mapping."""

import pytest

from labelprop.classes import ClassSet, normalise_name
from labelprop.config import compose_config
from labelprop.errors import InputError
from labelprop.paper_numbers import PAPER1_TABLE1
from labelprop.split import propagation_count, split_keyframes


def test_split_rule_reproduces_every_row_of_paper_table1():
    for frames, kf_all, kf_prop, kf_eval in PAPER1_TABLE1.values():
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
    assert split_keyframes(["000003"], 0.75, 0, "s") ["propagate"] == ["000003"]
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

"""Paper 1's training sets: GT, Prop-small (one per interval, seeded), Prop-large, unions."""

import numpy as np
import pytest

from labelprop.errors import InputError
from labelprop.geometry import Intrinsics
from labelprop.io import FrameStore, FrameStoreWriter, SequenceMeta
from labelprop.io.images import write_label
from labelprop.nets.trainsets import (
    TrainingSequence,
    build_training_sets,
    propagation_intervals,
    trainset_from_json,
    trainsets_to_json,
)


def make_store(root, name, n_frames, keyframes):
    ids = [f"{i:06d}" for i in range(n_frames)]
    meta = SequenceMeta(
        name=name,
        dataset="synthetic",
        intrinsics=Intrinsics(8, 6, 5, 5, 4, 3),
        class_set="paper1",
        keyframes=[ids[k] for k in keyframes],
    )
    with FrameStoreWriter(root / name, meta) as writer:
        for i, f in enumerate(ids):
            label = np.ones((6, 8), np.uint8) if i in keyframes else None
            writer.add_frame(f, float(i), np.zeros((6, 8, 3), np.uint8), np.zeros((6, 8), np.uint16), label=label)
    prop = root / "prop" / name
    for f in ids:
        write_label(prop / "labels" / f"{f}.png", np.full((6, 8), 2, np.uint8))
    return FrameStore(root / name), prop


def test_intervals_are_the_frames_strictly_between_keyframes():
    ids = [str(i) for i in range(8)]
    assert propagation_intervals(ids, ["0", "3", "4", "7"]) == [["1", "2"], ["5", "6"]]


def test_training_set_sizes_and_membership(tmp_path):
    a, prop_a = make_store(tmp_path, "a", 21, [0, 5, 10, 15, 20])
    b, prop_b = make_store(tmp_path, "b", 12, [0, 6, 11])
    seqs = [
        TrainingSequence(a, ["000000", "000005", "000015", "000020"], prop_a),  # 000010 evaluates
        TrainingSequence(b, ["000000", "000006", "000011"], prop_b),
    ]
    sets = build_training_sets(seqs, seed=0, every=5)
    assert len(sets["gt"]) == 7 and all(s.source == "gt" and "/labels/" in s.label for s in sets["gt"])
    # one propagated frame per interval: a has 3 intervals, b has 2
    small = sets["prop-small"]
    assert len(small) == 5 and all(s.source == "prop" for s in small)
    bounds = {"a": [0, 5, 15, 20], "b": [0, 6, 11]}
    for seq, marks in bounds.items():
        picks = sorted(int(s.frame) for s in small if s.sequence == seq)
        assert len(picks) == len(marks) - 1
        for pick, lo, hi in zip(picks, marks[:-1], marks[1:]):
            assert lo < pick < hi
    # every 5th frame, propagation keyframes excluded (a: 10 only; b: 5, 10)
    assert [(s.sequence, s.frame) for s in sets["prop-large"]] == [("a", "000010"), ("b", "000005"), ("b", "000010")]
    assert sets["gt+prop-small"] == sets["gt"] + small
    assert len(sets["gt+prop-large"]) == 10
    # seeded: the same seed draws the same frames, another seed (almost surely) others
    assert build_training_sets(seqs, seed=0)["prop-small"] == small
    assert any(build_training_sets(seqs, seed=s)["prop-small"] != small for s in range(1, 4))
    manifest = trainsets_to_json(sets, {"seed": 0})
    assert trainset_from_json(manifest, "prop-small") == small
    with pytest.raises(InputError, match="not in the manifest"):
        trainset_from_json(manifest, "nope")


def test_missing_propagated_label_names_the_file(tmp_path):
    a, prop_a = make_store(tmp_path, "a", 11, [0, 10])
    (prop_a / "labels" / "000005.png").unlink()
    with pytest.raises(InputError, match="000005.png"):
        build_training_sets([TrainingSequence(a, ["000000", "000010"], prop_a)], seed=0, every=5)
    with pytest.raises(InputError, match="not an annotated keyframe"):
        build_training_sets([TrainingSequence(a, ["000003"], prop_a)], seed=0, every=100)

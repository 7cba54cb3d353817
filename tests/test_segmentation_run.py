"""StreamGBH baseline, the segment file format, bad input, and a short run on a synthetic store."""

import dataclasses
import hashlib

import numpy as np
import pytest
import yaml

from labelprop.classes import ClassSet
from labelprop.config.segmentation import SegmentationConfig
from labelprop.errors import InputError
from labelprop.evaluation.mapping_table1 import score_sequences, table1
from labelprop.io import FrameStore, write_tum_poses
from labelprop.segmentation.consistent import poses_for_store, segment_sequence, segment_sequences
from labelprop.segmentation.matching import CARRIED, NEW
from labelprop.segmentation.region_graph import adjacency_pairs, fh_merge
from labelprop.segmentation.segment_files import SegmentedSequence, origin_from_labels, read_segments, write_segments
from labelprop.segmentation.streamgbh import (
    StreamGBH,
    choose_level,
    choose_level_total,
    streamgbh_sequences,
)

PARAMS = SegmentationConfig()


@pytest.fixture(scope="module")
def store(tmp_path_factory):
    from labelprop.datasets.generate import write_synthetic_sequence

    root = tmp_path_factory.mktemp("seg") / "scene1"
    classes = ClassSet.from_dict(yaml.safe_load(open("config/classes/nyu12.yaml")))
    dataset = {"seed": 0, "render": {"width": 160, "height": 120}}
    write_synthetic_sequence(
        root, {"name": "scene1", "seed": 101, "frames": 6, "keyframes": 2}, dataset, classes, progress=False
    )
    return FrameStore(root)


def test_fh_merge_anchors_never_join():
    edges = np.array([[0, 1], [1, 2]])
    roots = fh_merge(3, edges, np.zeros(2), np.ones(3), tau=10.0, anchors=np.array([True, False, True]))
    assert roots[0] != roots[2]
    assert roots[1] in (roots[0], roots[2])
    assert len(set(fh_merge(3, edges, np.zeros(2), np.ones(3), tau=10.0).tolist())) == 1


def test_adjacency_pairs():
    labels = np.array([[0, 0, 1], [2, 2, 1]])
    assert adjacency_pairs(labels).tolist() == [[0, 1], [0, 2], [1, 2]]


def two_halves(n_frames=6, size=(40, 60)):
    """A static two-colour video with a little noise: left red, right blue."""
    rng = np.random.default_rng(0)
    frames = []
    for _ in range(n_frames):
        frame = np.zeros(size + (3,), dtype=np.uint8)
        frame[:, : size[1] // 2] = (200, 30, 30)
        frame[:, size[1] // 2 :] = (30, 30, 200)
        frames.append(np.clip(frame + rng.integers(-8, 8, frame.shape), 0, 255).astype(np.uint8))
    return frames


def test_streamgbh_carries_ids_across_windows():
    params = dataclasses.replace(PARAMS.streamgbh, window=2, levels=6, base_min_size=20000)
    segmenter = StreamGBH(params, (40, 60))
    for frame in two_halves():
        segmenter.add(frame)
    segmenter.finish()
    labels = segmenter.labels(params.levels - 1)
    assert labels.shape == (6, 40, 60)
    assert len(np.unique(labels[:, :, :30])) == 1  # the left half is one supervoxel over all windows
    assert not set(np.unique(labels[:, :, :30]).tolist()) & set(np.unique(labels[:, :, 30:]).tolist())
    counts = [segmenter.segments_per_frame(k) for k in range(params.levels)]
    assert counts == sorted(counts, reverse=True)  # coarser with every level
    assert choose_level(segmenter, target=counts[1]) == counts.index(counts[1])
    assert choose_level(segmenter, target=None, level=99) == params.levels - 1


def test_level_matched_on_total_supervoxels():
    """Two levels with the same segments per frame: only the total count tells them apart."""
    params = dataclasses.replace(PARAMS.streamgbh, levels=2)
    segmenter = StreamGBH(params, (1, 2))
    segmenter.level0 = [np.array([[0, 1]], dtype=np.int32)] * 4
    # level 0 renames both segments every frame (8 supervoxels), level 1 keeps them (2)
    segmenter.lookups = [
        [np.array([2 * k + 1, 2 * k + 2], dtype=np.uint32) for k in range(4)],
        [np.array([1, 2], dtype=np.uint32)] * 4,
    ]
    assert segmenter.segments_per_frame(0) == segmenter.segments_per_frame(1) == 2
    assert [segmenter.segments_total(k) for k in range(2)] == [8, 2]
    assert choose_level_total(segmenter, 3) == 1 and choose_level_total(segmenter, 7) == 0


def test_origin_from_labels():
    labels = np.array([[[1, 2]], [[2, 3]]], dtype=np.uint32)
    assert origin_from_labels(labels).tolist() == [[0, 1, 0], [0, 2, 0], [1, 2, 1], [1, 3, 0]]


def test_segment_file_round_trip_and_errors(tmp_path):
    labels = np.arange(12, dtype=np.uint32).reshape(2, 2, 3) + 1
    sequence = SegmentedSequence("consistent", ["a", "b"], labels, origin_from_labels(labels))
    write_segments(tmp_path / "s.npz", sequence)
    back = read_segments(tmp_path / "s.npz")
    assert back.method == "consistent" and back.frame_ids == ["a", "b"]
    assert np.array_equal(back.labels, labels) and back.labels.dtype == np.uint32
    assert back.inherited(1).size == 0 and back.segments(1)[0].tolist() == list(range(7, 13))
    with pytest.raises(InputError, match="missing"):
        read_segments(tmp_path / "none.npz")
    (tmp_path / "bad.npz").write_bytes(b"not a zip")
    with pytest.raises(InputError, match="unreadable"):
        read_segments(tmp_path / "bad.npz")
    np.savez(tmp_path / "other.npz", labels=labels)
    with pytest.raises(InputError, match="arrays"):
        read_segments(tmp_path / "other.npz")


def test_pose_file_must_cover_the_sequence(store, tmp_path):
    poses = store.poses_gt()
    write_tum_poses(tmp_path / "short.txt", store.meta.timestamps[:3], [poses[f] for f in store.frame_ids[:3]])
    with pytest.raises(InputError, match="3 poses for the 6 frames"):
        poses_for_store(store, tmp_path / "short.txt")
    with pytest.raises(InputError, match="no pose for frames"):
        segment_sequence(store, {}, PARAMS, progress=False)


def test_short_run_on_a_synthetic_store(store, tmp_path):
    write_tum_poses(tmp_path / "gt.txt", store.meta.timestamps, [store.poses_gt()[f] for f in store.frame_ids])
    ours = segment_sequence(store, poses_for_store(store, tmp_path / "gt.txt"), PARAMS, progress=False)
    assert ours.labels.shape == (6, 120, 160) and ours.labels.min() >= 1
    # ids persist: most of each frame's segments came from the previous frame
    for k in range(1, 6):
        assert len(ours.inherited(k)) >= 0.5 * len(ours.segments(k)[0])
    baselines, summary = streamgbh_sequences(
        store, PARAMS.streamgbh, ours.mean_segments_per_frame(), ours.segments_total(), progress=False
    )
    baseline = baselines["streamgbh"]
    assert baseline.labels.shape == ours.labels.shape
    counts, totals = summary["segments_per_frame_by_level"], summary["segments_total_by_level"]
    assert summary["level"] == int(np.argmin([abs(c - ours.mean_segments_per_frame()) for c in counts]))
    assert summary["total_level"] == int(np.argmin([abs(c - ours.segments_total()) for c in totals]))
    assert baselines["streamgbh_total"].segments_total() == totals[summary["total_level"]]
    scores = score_sequences(
        store, {"streamgbh": baseline, "consistent": ours}, PARAMS, poses_for_store(store, tmp_path / "gt.txt")
    )
    rows = []
    for method, score in scores.items():
        assert 0 <= score["accuracy_3d"] <= score["accuracy_2d"] + 1e-9 <= 1 + 1e-9
        assert 0 <= score["explained_variation"] <= 1 and score["ue_3d_median"] >= 0
        assert 0 <= score["switch_fraction"] <= 1 and 1 <= score["mean_segment_frames"] <= 6
        rows.append({"scene": "scene1", "paper_scene": "scene1", "method": method, **score})
    table = table1(rows)
    assert (
        list(table["method"]) == ["streamgbh", "consistent"] * 2
        and list(table["scene"]) == ["scene1"] * 2 + ["mean"] * 2
    )
    assert table.loc[1, "paper_accuracy_3d"] == pytest.approx(0.7793)


def test_one_pass_gives_ours_and_both_controls(store):
    sequences = segment_sequences(store, store.poses_gt(), PARAMS, progress=False)
    assert list(sequences) == ["consistent", "consistent_nocarry", "independent"]
    assert all(s.method == m and s.labels.shape == (6, 120, 160) for m, s in sequences.items())
    ours, nocarry, independent = sequences.values()
    # ours is what the single-matcher code wrote before the controls (digest of its labels and origin)
    digest = hashlib.sha256(
        ours.labels.astype(np.uint32).tobytes() + ours.origin.astype(np.uint32).tobytes()
    ).hexdigest()
    assert digest.startswith("ee7abe4d3dab1a2c")
    assert (ours.origin[:, 2] == CARRIED).any() and not (nocarry.origin[:, 2] == CARRIED).any()
    assert len(nocarry.inherited(3)) > 0  # still matched, only case 3 is off
    ids = independent.origin[:, 1]
    assert len(np.unique(ids)) == len(ids) and (independent.origin[:, 2] == NEW).all()  # no id in two frames
    # the same per-frame segments: each frame's partition is the same up to renaming
    for k in range(6):
        pairs = np.unique(np.stack([independent.labels[k].ravel(), nocarry.labels[k].ravel()]), axis=1)
        assert len(np.unique(pairs[0])) == pairs.shape[1]


def test_scores_need_instances_and_matching_frames(store):
    labels = np.ones((2, 120, 160), dtype=np.uint32)
    other = SegmentedSequence("consistent", ["x", "y"], labels, origin_from_labels(labels))
    with pytest.raises(InputError, match="other frames"):
        score_sequences(store, {"consistent": other}, PARAMS, store.poses_gt())

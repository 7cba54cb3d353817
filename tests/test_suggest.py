"""Next-frame selection (labelprop.suggest): the greedy choice on hand-made footprints and on a
tiny store with a known answer (its speed on 1,000 real frames: benchmarks/bench_suggest.py)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import sparse

from labelprop.geometry import Intrinsics
from labelprop.io import FrameStore, SequenceMeta
from labelprop.io.framestore import FrameStoreWriter
from labelprop.suggest.footprints import Footprints
from labelprop.suggest.greedy import greedy_picks
from labelprop.suggest.select import suggest_frames


def prints(rows: list[list[int]], need=None) -> Footprints:
    """Footprints of frames seeing the listed voxels (one sampled pixel each)."""
    ids = [f"{i:02d}" for i in range(len(rows))]
    r = [i for i, vs in enumerate(rows) for _ in vs]
    c = [v for vs in rows for v in vs]
    seen = sparse.csr_matrix((np.ones(len(c)), (r, c)), shape=(len(rows), max(c) + 1))
    weights = seen.copy()
    if need is not None:
        weights.data = np.asarray(need, float)
    return Footprints(ids, seen, weights, 1)


def test_the_frame_seeing_most_of_the_video_comes_first():
    # frames 0-2 see a room corner, 3-5 the other side; frame 1 and 4 see the most of each
    fp = prints([[0, 1], [0, 1, 2, 3], [2, 3], [4, 5], [4, 5, 6, 7], [6, 7]])
    picks = greedy_picks(fp, [], 2)
    assert [p.frame_id for p in picks] == ["01", "04"] and picks[0].gain >= picks[1].gain


def test_annotated_frames_are_never_suggested_and_what_they_cover_counts_as_done():
    fp = prints([[0, 1], [0, 1, 2, 3], [2, 3], [4, 5], [4, 5, 6, 7], [6, 7]])
    picks = greedy_picks(fp, ["01"], 5)
    assert "01" not in [p.frame_id for p in picks] and picks[0].frame_id == "04"
    assert greedy_picks(prints([[0], [0]]), ["00", "01"], 3) == []


def test_only_the_two_nearest_keyframes_are_sources():
    # frame 2 sees what frame 0 sees, but keyframe 1 lies between them: frame 0 cannot label frame 2
    fp = prints([[0], [9], [0]])
    picks = greedy_picks(fp, ["00", "01"], 1)
    assert [p.frame_id for p in picks] == ["02"]


def test_low_confidence_draws_the_next_frame():
    fp = prints([[0], [0], [1], [1]], need=[0.0, 0.1, 0.9, 0.9])
    assert greedy_picks(fp, [], 1, known_need=True)[0].frame_id in ("02", "03")


def two_places_store(root) -> FrameStore:
    """Four 32x24 frames facing a wall 2 m away: frames 0 and 1 from one place, frames 2 and 3
    from another 10 m away, so each pair sees voxels the other pair never sees."""
    meta = SequenceMeta("two_places", "folder", Intrinsics(32, 24, 30.0, 30.0, 16.0, 12.0), "paper1")
    depth = np.full((24, 32), 2000, np.uint16)
    with FrameStoreWriter(root, meta) as writer:
        for n, x in enumerate([0.0, 0.0, 10.0, 10.0]):
            pose = np.eye(4)
            pose[0, 3] = x
            writer.add_frame(f"{n:02d}", n / 30, np.zeros((24, 32, 3), np.uint8), depth, pose=pose)
    return FrameStore(root)


def test_suggest_on_a_tiny_store_takes_the_unseen_place(tmp_path):
    """Known answer: frame 00 is annotated and covers 01 (same view); 02 and 03 show the other
    place. Annotating 02 labels 02 and 03, half of the measured pixels; the tie with 03 goes to
    the earlier frame. Nothing more is worth annotating after that."""
    store = two_places_store(tmp_path / "store")
    picks = suggest_frames(store, store.poses_gt(), ["00"], 3, pixel_step=4)
    assert [p.frame_id for p in picks] == ["02"]
    assert picks[0].share == pytest.approx(0.5) and picks[0].gain == 2 * 6 * 8  # two frames of 6x8 sampled pixels

"""Next-frame selection (labelprop.suggest): the greedy choice on hand-made footprints, and its
speed on the 1,000 real 7-Scenes frames (at most 2 s of one core)."""

from __future__ import annotations

import time

import numpy as np
from scipy import sparse

from labelprop.datasets.sevenscenes import read_pose
from labelprop.io import FrameStore, SequenceMeta, write_tum_poses
from labelprop.suggest import suggest_frames
from labelprop.suggest.footprints import Footprints
from labelprop.suggest.greedy import greedy_picks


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


def kitchen_store(redkitchen, root) -> FrameStore:
    """A store over the 1,000 real frames whose depth/ links to the originals (suggest reads depth and poses only)."""
    (root / "depth").mkdir(parents=True)
    ids = [f"{n:06d}" for n in range(1000)]
    for frame_id in ids:
        (root / "depth" / f"{frame_id}.png").symlink_to(redkitchen / f"frame-{frame_id}.depth.png")
    write_tum_poses(root / "poses_gt.txt", [n / 30 for n in range(1000)], [read_pose(redkitchen / f"frame-{i}.pose.txt") for i in ids])
    meta = SequenceMeta("redkitchen", "sevenscenes", 640, 480, 585.0, 585.0, 320.0, 240.0, "paper1", ids,
                        [n / 30 for n in range(1000)], has_poses=True, color_format="jpg")
    (root / "sequence.json").write_text(meta.to_json())
    return FrameStore(root)


def test_a_thousand_frames_in_two_seconds_of_one_core(redkitchen, tmp_path):
    store = kitchen_store(redkitchen, tmp_path / "store")
    poses = store.poses_gt()
    start = time.process_time()
    picks = suggest_frames(store, poses, ["000000"], 10)
    seconds = time.process_time() - start
    assert seconds < 2.0, f"suggest took {seconds:.2f} s of CPU for 1,000 frames"
    ids = [p.frame_id for p in picks]
    assert len(ids) == 10 and len(set(ids)) == 10 and "000000" not in ids
    # spread over the video, not bunched next to the annotated frame
    assert np.ptp([int(i) for i in ids]) > 500
    assert sum(p.share for p in picks) <= 1.0 + 1e-9

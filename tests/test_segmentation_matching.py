"""The four matching cases of paper 2, section 3.3, on a constructed two-frame example."""

import numpy as np

from labelprop.config.segmentation import MatchingConfig
from labelprop.geometry import Intrinsics
from labelprop.segmentation.matching import CARRIED, MATCHED, NEW, back_projection, best_correspondences, match_segments

INTR = Intrinsics(8, 3, 10.0, 10.0, 3.5, 1.0)
MATCHING = MatchingConfig()  # the schema's depth range and occlusion tolerance
A, B, C, D, E = 10, 20, 30, 40, 50


def links(depth_next, depth_prev, next_to_prev):
    """back_projection with the schema's matching settings."""
    m = MATCHING
    return back_projection(
        depth_next, depth_prev, next_to_prev, INTR, m.min_depth_m, m.max_depth_m, m.occlusion_tolerance
    )


def two_frames():
    prev = np.array([[A, A, B, B, B, C, D, D]] * 2 + [[E] * 8], dtype=np.uint32)
    # s0 = A; s1 + s2 split B (s1 larger); s3 covers C and D (mostly D); s4 has no depth
    nxt = np.array([[0, 0, 1, 1, 2, 3, 3, 3]] * 2 + [[4] * 8], dtype=np.int32)
    depth_prev = np.full((3, 8), 2.0, dtype=np.float32)
    depth_next = depth_prev.copy()
    depth_next[2] = 0.0
    return prev, nxt, depth_prev, depth_next


def test_identity_back_projection_links_same_pixels():
    _, _, depth_prev, depth_next = two_frames()
    next_index, prev_index = links(depth_next, depth_prev, np.eye(4))
    assert np.array_equal(next_index, prev_index)
    assert np.array_equal(next_index, np.arange(16))  # the row without depth has no correspondence


def test_four_cases():
    prev, nxt, depth_prev, depth_next = two_frames()
    next_index, prev_index = links(depth_next, depth_prev, np.eye(4))
    result = match_segments(prev, nxt, next_index, prev_index, 100, True, 0)
    row = result.ids[0].tolist()
    assert row[:4] == [A, A, B, B]  # mutual best matches keep their ids
    assert row[4] == 100  # s2 is part of B, whose best match is s1: new id
    assert row[5] == C  # C's best match s3 prefers D: C disappears, carried with its id
    assert row[6:] == [D, D]
    assert result.ids[2].tolist() == [101] * 8  # r(s4) = NULL: new id
    cases = dict(zip(result.segment_ids.tolist(), result.cases.tolist()))
    assert cases == {A: MATCHED, B: MATCHED, C: CARRIED, D: MATCHED, 100: NEW, 101: NEW}
    assert result.next_free_id == 102
    assert E not in cases  # E has no correspondence at all: nothing to carry


def test_without_carrying_the_merged_segment_takes_over():
    prev, nxt, depth_prev, depth_next = two_frames()
    next_index, prev_index = links(depth_next, depth_prev, np.eye(4))
    result = match_segments(prev, nxt, next_index, prev_index, 100, False, 0)
    assert result.ids[0, 5] == D


def test_small_carried_fragments_are_dropped():
    prev, nxt, depth_prev, depth_next = two_frames()
    next_index, prev_index = links(depth_next, depth_prev, np.eye(4))
    # 2 carried pixels; min size 10**6 at 640x480 is > 2 pixels at 8x3
    result = match_segments(prev, nxt, next_index, prev_index, 100, True, 10**6)
    assert result.ids[0, 5] == D


def test_best_correspondences_null():
    weights = np.array([[0, 3], [0, 0]])
    forward, reverse = best_correspondences(weights)
    assert forward.tolist() == [1, -1]
    assert reverse.tolist() == [-1, 0]


def test_back_projection_follows_the_camera_motion():
    depth = np.full((3, 8), 2.0, dtype=np.float32)
    next_to_prev = np.eye(4)
    next_to_prev[0, 3] = 0.4  # prev camera sits 0.4 m to the left: points appear fx * 0.4 / 2 = 2 px further right
    next_index, prev_index = links(depth, depth, next_to_prev)
    u_next, u_prev = next_index % 8, prev_index % 8
    assert np.all(u_prev == u_next + 2)
    assert np.all(next_index // 8 == prev_index // 8)
    assert len(next_index) == 3 * 6  # the two right-most columns leave frame t


def test_occluded_pixels_have_no_correspondence():
    depth_next = np.full((3, 8), 2.0, dtype=np.float32)
    depth_prev = depth_next.copy()
    depth_prev[:, :4] = 1.0  # something nearer hides these pixels in frame t
    next_index, _ = links(depth_next, depth_prev, np.eye(4))
    assert np.all(next_index % 8 >= 4)
    depth_prev[:, :2] = 0.0  # no measurement in t: cannot tell, keep
    next_index, _ = links(depth_next, depth_prev, np.eye(4))
    assert set((next_index % 8).tolist()) == {0, 1, 4, 5, 6, 7}

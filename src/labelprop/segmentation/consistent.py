"""Temporally consistent segmentation of an RGB-D sequence (paper 2, section 3).

Each frame is segmented on its own (Felzenszwalb-Huttenlocher); frame t+1's segments are then
matched to frame t's consistent segments through the 3D transform (matching.py), so a segment
keeps its id for as long as the camera sees it.
"""

from __future__ import annotations

from typing import Iterable, Iterator

import numpy as np

from tqdm import tqdm

from labelprop.arrays import distinct
from labelprop.errors import InputError
from labelprop.geometry import Intrinsics, relative_pose
from labelprop.segmentation.graph_segments import segment_frame
from labelprop.segmentation.matching import NEW, back_projection, match_segments
from labelprop.segmentation.store import SegmentedSequence


def consistent_frames(frames: Iterable[tuple[np.ndarray, np.ndarray, np.ndarray]], intr: Intrinsics, params: dict) -> Iterator[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """frames: (color uint8 (H, W, 3), depth metres (H, W), camera-to-world pose 4x4) in order.
    Yields (ids (H, W) uint32, segment ids present, their cases) per frame."""
    fh, match = params["felzenszwalb"], params["matching"]
    prev = None
    next_free = 1
    for color, depth, pose in frames:
        labels = segment_frame(color, fh["scale"], fh["sigma"], fh["min_size"])
        if prev is None:
            ids = (labels + next_free).astype(np.uint32)
            next_free = int(ids.max()) + 1
            present = distinct(ids)
            result = (ids, present, np.full(len(present), NEW))
        else:
            prev_ids, prev_depth, prev_pose = prev
            next_index, prev_index = back_projection(
                depth, prev_depth, relative_pose(pose, prev_pose), intr,
                match["min_depth_m"], match["max_depth_m"], match["occlusion_tolerance"],
            )
            matched = match_segments(prev_ids, labels, next_index, prev_index, next_free, match["carry_disappearing"], match["min_carried_size"])
            next_free = matched.next_free_id
            result = (matched.ids, matched.segment_ids, matched.cases)
        prev = (result[0], depth, pose)
        yield result


def segment_sequence(store, poses: dict[str, np.ndarray], params: dict, progress: bool = True) -> SegmentedSequence:
    """Consistent segmentation of every frame of a FrameStore, with camera-to-world `poses` per frame id."""
    missing = [f for f in store.frame_ids if f not in poses]
    if missing:
        raise InputError(None, f"sequence {store.name}: no pose for frames {missing[:3]} (the pose file must cover every frame)")
    frames = ((store.color(f), store.depth_m(f), poses[f]) for f in store.frame_ids)
    labels, origin = [], []
    stream = consistent_frames(frames, store.intrinsics, params)
    for index, (ids, present, cases) in enumerate(tqdm(stream, total=len(store.frame_ids), desc=f"segment {store.name}", disable=not progress)):
        labels.append(ids)
        origin.append(np.stack([np.full(len(present), index), present, cases], axis=1))
    return SegmentedSequence("consistent", list(store.frame_ids), np.stack(labels), np.concatenate(origin).astype(np.uint32))


def poses_for_store(store, path) -> dict[str, np.ndarray]:
    """Camera-to-world pose per frame id from a TUM trajectory with one pose per frame, in order."""
    from labelprop.io.poses import read_tum_poses

    stamps, poses = read_tum_poses(path)
    if len(poses) != len(store.frame_ids):
        raise InputError(path, f"{len(poses)} poses for the {len(store.frame_ids)} frames of {store.name}: re-run the poses rule")
    if not np.allclose(stamps, store.meta.timestamps, atol=1e-4):
        raise InputError(path, f"timestamps do not match the frames of {store.name}: the trajectory belongs to another sequence")
    return dict(zip(store.frame_ids, poses))

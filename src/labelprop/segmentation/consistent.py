"""Temporally consistent segmentation of an RGB-D sequence (paper 2, section 3).

Each frame is segmented on its own (Felzenszwalb-Huttenlocher); frame t+1's segments are then
matched to frame t's consistent segments through the 3D transform (matching.py), so a segment
keeps its id for as long as the camera sees it.

One pass also yields the two controls of Table 1 from the same per-frame segments and the same
correspondences, so they cost only their matching: "consistent_nocarry" (case 3, carried
segments, switched off) and "independent" (fresh ids every frame: no temporal consistency).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Iterator, Mapping

import numpy as np
from tqdm import tqdm

from labelprop.arrays import distinct
from labelprop.config.segmentation import SegmentationConfig
from labelprop.config.structured import structured
from labelprop.errors import InputError
from labelprop.geometry import Intrinsics, relative_pose
from labelprop.segmentation.graph_segments import felzenszwalb_segments
from labelprop.segmentation.matching import NEW, back_projection, match_segments
from labelprop.segmentation.segment_files import SegmentedSequence

SEGMENTATIONS = ("consistent", "consistent_nocarry", "independent")  # method names, one file each


@dataclass
class _Ids:
    """Ids of one segmentation, frame by frame: matched to the previous frame (`match`) or fresh."""

    match: bool
    carry: bool = True
    min_carried_size: int = 0
    prev: np.ndarray | None = None
    next_free: int = 1

    def step(
        self, labels: np.ndarray, correspondences: tuple[np.ndarray, np.ndarray] | None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        if self.match and correspondences is not None:
            matched = match_segments(
                self.prev, labels, *correspondences, self.next_free, self.carry, self.min_carried_size
            )
            self.next_free = matched.next_free_id
            result = (matched.ids, matched.segment_ids, matched.cases)
        else:
            ids = (labels + self.next_free).astype(np.uint32)
            self.next_free = int(ids.max()) + 1
            present = distinct(ids)
            result = (ids, present, np.full(len(present), NEW))
        self.prev = result[0]
        return result


def segmentation_frames(
    frames: Iterable[tuple[np.ndarray, np.ndarray, np.ndarray]], intr: Intrinsics, params: SegmentationConfig | Mapping
) -> Iterator[dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]]:
    """frames: (color uint8 (H, W, 3), depth metres (H, W), camera-to-world pose 4x4) in order.
    Yields per frame {method: (ids (H, W) uint32, segment ids present, their cases)} for every
    method of SEGMENTATIONS, all from one Felzenszwalb segmentation of the frame. `params` is the
    segmentation group (its composed dict is accepted too, for callers holding the plain config)."""
    params = structured(SegmentationConfig, params, "segmentation")
    fh, match = params.felzenszwalb, params.matching
    tracks = {
        "consistent": _Ids(True, match.carry_disappearing, match.min_carried_size),
        "consistent_nocarry": _Ids(True, False, match.min_carried_size),
        "independent": _Ids(False),
    }
    prev = None
    for color, depth, pose in frames:
        labels = felzenszwalb_segments(color, fh)
        correspondences = None
        if prev is not None:
            prev_depth, prev_pose = prev
            correspondences = back_projection(
                depth,
                prev_depth,
                relative_pose(pose, prev_pose),
                intr,
                match.min_depth_m,
                match.max_depth_m,
                match.occlusion_tolerance,
            )
        prev = (depth, pose)
        yield {method: track.step(labels, correspondences) for method, track in tracks.items()}


def consistent_frames(
    frames: Iterable[tuple[np.ndarray, np.ndarray, np.ndarray]], intr: Intrinsics, params: SegmentationConfig | Mapping
) -> Iterator[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """The consistent segmentation alone of `segmentation_frames`."""
    for result in segmentation_frames(frames, intr, params):
        yield result["consistent"]


def segment_sequences(
    store, poses: dict[str, np.ndarray], params: SegmentationConfig | Mapping, progress: bool = True
) -> dict[str, SegmentedSequence]:
    """Every segmentation of SEGMENTATIONS of a FrameStore, with camera-to-world `poses` per frame id."""
    frames = (
        (store.color(f), store.depth_m(f), pose) for f, pose in zip(store.frame_ids, poses_in_order(store, poses))
    )
    labels = {method: [] for method in SEGMENTATIONS}
    origin = {method: [] for method in SEGMENTATIONS}
    stream = segmentation_frames(frames, store.intrinsics, params)
    for index, results in enumerate(
        tqdm(stream, total=len(store.frame_ids), desc=f"segment {store.name}", disable=not progress)
    ):
        for method, (ids, present, cases) in results.items():
            labels[method].append(ids)
            origin[method].append(np.stack([np.full(len(present), index), present, cases], axis=1))
    return {
        method: SegmentedSequence(
            method, list(store.frame_ids), np.stack(labels[method]), np.concatenate(origin[method]).astype(np.uint32)
        )
        for method in SEGMENTATIONS
    }


def segment_sequence(
    store, poses: dict[str, np.ndarray], params: SegmentationConfig | Mapping, progress: bool = True
) -> SegmentedSequence:
    """Consistent segmentation of every frame of a FrameStore, with camera-to-world `poses` per frame id."""
    return segment_sequences(store, poses, params, progress)["consistent"]


def poses_in_order(store, poses: dict[str, np.ndarray]) -> list[np.ndarray]:
    """The pose of every frame of the store, in frame order."""
    missing = [f for f in store.frame_ids if f not in poses]
    if missing:
        raise InputError(
            None, f"sequence {store.name}: no pose for frames {missing[:3]} (the pose file must cover every frame)"
        )
    return [poses[f] for f in store.frame_ids]


def poses_for_store(store, path) -> dict[str, np.ndarray]:
    """Camera-to-world pose per frame id from a TUM trajectory with one pose per frame, in order."""
    from labelprop.io.tum_trajectory import read_tum_poses

    stamps, poses = read_tum_poses(path)
    if len(poses) != len(store.frame_ids):
        raise InputError(
            path, f"{len(poses)} poses for the {len(store.frame_ids)} frames of {store.name}: re-run the poses rule"
        )
    if not np.allclose(stamps, store.meta.timestamps, atol=1e-4):
        raise InputError(
            path, f"timestamps do not match the frames of {store.name}: the trajectory belongs to another sequence"
        )
    return dict(zip(store.frame_ids, poses))

"""Which frames paper 2 maps, and in which world frame (paper 2, sections 3.1 and 4).

The paper runs its own visual odometry over the video and segments, classifies and fuses only
keyframes taken when the camera has moved enough, so consecutive processed frames are far
apart: that is where matching segments through the 3D transform earns its keep. Its world
frame is its own: the first camera at the origin, gravity and the floor estimated from the
data. This module reproduces both:

  motion_keyframes  every frame at least `min_translation_m` or `min_rotation_deg` away from the
                    last kept one (plus the annotated keyframes, which the classifier's
                    `keyframes` protocol and Table 2's test frames name)
  gravity_frame     the trajectory re-anchored at its first camera (no ground-truth anchor), then
                    turned so the up direction estimated from the surface normals of the kept
                    frames (Gupta et al.'s iteration, semantics/gravity.py, over all frames
                    at once) is +z, and shifted so the floor (a low percentile of the points'
                    height) is z = 0: the frame the segment features' heights expect
"""

from __future__ import annotations

import os
import shutil
from dataclasses import replace
from pathlib import Path

import numpy as np

from labelprop.config.mapping import MappingFeaturesConfig, MappingFramesConfig
from labelprop.geometry import invert_rigid
from labelprop.io.atomic import atomic_directory
from labelprop.io.tum_trajectory import write_tum_poses
from labelprop.semantics.features import camera_points, estimate_floor_height, pixel_normals, to_world
from labelprop.semantics.gravity import CAMERA_UP, gravity_aligned_pose, gravity_up

SELECTIONS = ("motion", "all")
GRAVITY = ("estimate", "world")
NORMALS_PER_FRAME = 4000  # normals and heights drawn per frame (evenly spaced): enough for a 3x3 scatter


def scaled_step(step_at_640: int, width: int) -> int:
    """A pixel baseline given at 640 pixels wide, for an image `width` wide."""
    return max(1, int(round(step_at_640 * width / 640)))


def rotation_deg(a: np.ndarray, b: np.ndarray) -> float:
    """Angle of the rotation between two camera-to-world poses, degrees."""
    r = a[:3, :3].T @ b[:3, :3]
    return float(np.degrees(np.arccos(np.clip((np.trace(r) - 1.0) / 2.0, -1.0, 1.0))))


def motion_keyframes(
    poses: list[np.ndarray], min_translation_m: float, min_rotation_deg: float, forced: set[int] = frozenset()
) -> list[int]:
    """Indices of the frames kept: the first, then each frame at least min_translation_m or
    min_rotation_deg from the last kept one; `forced` indices are kept too (and count as kept)."""
    kept: list[int] = []
    for index, pose in enumerate(poses):
        if not kept or index in forced:
            kept.append(index)
            continue
        last = poses[kept[-1]]
        moved = float(np.linalg.norm(pose[:3, 3] - last[:3, 3]))
        if moved >= min_translation_m or rotation_deg(last, pose) >= min_rotation_deg:
            kept.append(index)
    return kept


def _even(n: int, count: int) -> np.ndarray:
    return np.linspace(0, n - 1, min(n, count)).astype(np.int64) if n else np.zeros(0, np.int64)


def sample_points(
    store, frame_ids: list[str], features: MappingFeaturesConfig
) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Camera points and validity of each frame, its depth read once for both the up direction
    and the floor."""
    return {
        f: camera_points(store.depth_m(f), store.intrinsics, features.min_depth_m, features.max_depth_m)
        for f in frame_ids
    }


def estimate_up(
    points: dict[str, tuple[np.ndarray, np.ndarray]], poses: dict[str, np.ndarray], normal_step: int
) -> np.ndarray:
    """Unit up vector in the trajectory's world frame, from the normals of the frames in `points`."""
    normals, initial = [], None
    for frame_id, (camera, valid) in points.items():
        n = pixel_normals(camera, valid, normal_step).reshape(-1, 3)
        n = n[np.linalg.norm(n, axis=1) > 0.5]
        rotation = poses[frame_id][:3, :3]
        normals.append(n[_even(len(n), NORMALS_PER_FRAME)] @ rotation.T)
        if initial is None:
            initial = rotation @ CAMERA_UP  # the first camera held upright
    return gravity_up(np.concatenate(normals), initial=initial)


def floor_height(
    points: dict[str, tuple[np.ndarray, np.ndarray]], poses: dict[str, np.ndarray], percentile: float
) -> float:
    heights = []
    for frame_id, (camera, valid) in points.items():
        z = to_world(poses[frame_id], camera)[..., 2][valid]
        heights.append(z[_even(len(z), NORMALS_PER_FRAME)])
    return estimate_floor_height(np.concatenate(heights), percentile)


def mapped_frames(store, poses: dict[str, np.ndarray], frames: MappingFramesConfig) -> tuple[list[str], dict]:
    """(frame ids paper 2 maps under mapping.frames, the mean motion between consecutive ones)."""
    if frames.selection not in SELECTIONS:
        raise ValueError(f"mapping.frames.selection must be one of {SELECTIONS}, found {frames.selection!r}")
    if frames.gravity not in GRAVITY:
        raise ValueError(f"mapping.frames.gravity must be one of {GRAVITY}, found {frames.gravity!r}")
    trajectory = [poses[f] for f in store.frame_ids]
    if frames.selection == "all":
        kept = list(range(len(trajectory)))
    else:
        annotated = {store.frame_ids.index(k) for k in store.keyframes}
        kept = motion_keyframes(trajectory, frames.min_translation_m, frames.min_rotation_deg, annotated)
    steps = list(zip(kept[:-1], kept[1:]))
    motion = {
        "mean_translation_m": float(
            np.mean([np.linalg.norm(trajectory[b][:3, 3] - trajectory[a][:3, 3]) for a, b in steps])
        )
        if steps
        else 0.0,
        "mean_rotation_deg": float(np.mean([rotation_deg(trajectory[a], trajectory[b]) for a, b in steps]))
        if steps
        else 0.0,
    }
    return [store.frame_ids[i] for i in kept], motion


def gravity_frame(
    store,
    sample_ids: list[str],
    frame_ids: list[str],
    poses: dict[str, np.ndarray],
    features: MappingFeaturesConfig,
    normal_step: int,
) -> tuple[dict[str, np.ndarray], dict]:
    """(poses of `frame_ids` in the estimated gravity frame, what was estimated from the frames
    `sample_ids`: the up direction from normals `normal_step` pixels wide, the floor from the
    features' depth range and floor percentile). With ground-truth poses of the synthetic world
    (z up, floor at z = 0) in the store, the report holds the errors against them."""
    first = invert_rigid(poses[frame_ids[0]])
    anchored = {f: first @ poses[f] for f in frame_ids}
    points = sample_points(store, sample_ids, features)
    up = estimate_up(points, anchored, normal_step)
    turn = gravity_aligned_pose(up)
    turned = {f: turn @ anchored[f] for f in frame_ids}
    floor = floor_height(points, turned, features.floor_percentile)
    shift = np.eye(4)
    shift[2, 3] = -floor
    aligned = {f: shift @ turned[f] for f in frame_ids}
    # the anchored world is the first camera's frame: `up` is seen from the first camera
    report = {
        "up_in_first_camera": up.tolist(),
        "first_camera_height_m": -floor,
        "up_error_deg": None,
        "height_error_m": None,
    }
    if store.meta.has_poses and store.meta.dataset == "synthetic":  # a world known to be z up, floor at 0
        truth = store.poses_gt()[frame_ids[0]]
        true_up = truth[:3, :3].T @ np.array([0.0, 0.0, 1.0])
        report["up_error_deg"] = float(np.degrees(np.arccos(np.clip(true_up @ up, -1.0, 1.0))))
        report["height_error_m"] = float(-floor - truth[2, 3])
    return aligned, report


def world_frame(frame_ids: list[str], poses: dict[str, np.ndarray]) -> tuple[dict[str, np.ndarray], dict]:
    """The trajectory as it is (gravity: world): the synthetic world's z up and floor at 0."""
    return {f: poses[f] for f in frame_ids}, {
        "up_in_first_camera": None,
        "first_camera_height_m": None,
        "up_error_deg": None,
        "height_error_m": None,
    }


def write_frame_subset(store, frame_ids: list[str], root: str | Path) -> None:
    """A frame store holding only `frame_ids` of `store`: the same files (hard links where the
    file system allows, copies otherwise) and a sequence.json listing just them."""
    keep = set(frame_ids)
    meta = store.meta
    index = {f: i for i, f in enumerate(meta.frame_ids)}
    subset = replace(
        meta,
        frame_ids=list(frame_ids),
        timestamps=[meta.timestamps[index[f]] for f in frame_ids],
        keyframes=[k for k in meta.keyframes if k in keep],
        evaluation_only=[k for k in meta.evaluation_only if k in keep],
    )
    with atomic_directory(root) as tmp:
        for sub in ("color", "depth", "labels", "gt", "instances"):
            source = store.root / sub
            if not source.is_dir():
                continue
            (tmp / sub).mkdir()
            for path in sorted(source.iterdir()):
                if path.stem in keep:
                    _link_or_copy(path, tmp / sub / path.name)
        if meta.has_poses:
            truth = store.poses_gt()
            write_tum_poses(tmp / "poses_gt.txt", subset.timestamps, [truth[f] for f in frame_ids])
        subset.validate(Path(root) / "sequence.json")
        (tmp / "sequence.json").write_text(subset.to_json())


def _link_or_copy(source: Path, target: Path) -> None:
    try:
        os.link(source, target)
    except OSError:
        shutil.copy2(source, target)

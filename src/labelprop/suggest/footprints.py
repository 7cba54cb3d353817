"""What each frame sees in 3D: its depth points, sampled on a pixel grid, as world voxels.

Two frames that see the same voxel can pass labels to each other by projection, so the voxel
sets are all the geometry next-frame selection needs. Reading every depth map of a long video
costs more than the selection itself, so frames are sampled every `stride` frames (30 Hz video
barely moves between neighbours) and each sampled frame stands for the frames around it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable, Optional

import numpy as np
from tqdm import tqdm

from labelprop.geometry import backproject, transform_points
from labelprop.io import FrameStore
from labelprop.mapping.fusion import pack_keys, voxel_keys

if TYPE_CHECKING:  # SciPy loads only when footprints are built: the review page reads sampled_frames from here
    from scipy import sparse


@dataclass
class Footprints:
    """Sampled frames and the voxels each sees, as CSR matrices (frames x voxels).

    seen: sampled pixels of the frame that fall in the voxel; need: the same pixels weighted by
    how much each still needs a label (1 - propagation confidence, or 1 where none is known).
    """

    frames: list[str]
    seen: sparse.csr_matrix
    need: sparse.csr_matrix
    stride: int


def sampled_frames(frame_ids: list[str], max_frames: int, always=()) -> tuple[list[str], int]:
    """Every stride-th frame (at most about max_frames of them) plus the frames in `always`
    (the annotated ones, which must be sources), in sequence order; and the stride."""
    stride = max(1, -(-len(frame_ids) // max_frames))
    keep = set(always)
    return [f for i, f in enumerate(frame_ids) if i % stride == 0 or f in keep], stride


def footprints(
    store: FrameStore,
    poses: dict[str, np.ndarray],
    frames: list[str],
    stride: int,
    need_of: Optional[Callable[[str], Optional[np.ndarray]]] = None,
    voxel_m: float = 0.05,
    pixel_step: int = 8,
    progress: bool = False,
) -> Footprints:
    """The voxel footprint of each of `frames` (each needs a pose and a depth map); need_of(frame)
    gives an (H, W) need in [0, 1] for a frame, or None for 1 everywhere."""
    from scipy import sparse

    rays = backproject(np.ones((store.size[1], store.size[0]), np.float32), store.intrinsics)[
        ::pixel_step, ::pixel_step
    ]
    keys, needs, counts = [], [], []
    for frame_id in tqdm(frames, desc=f"footprints {store.name}", unit="frame", disable=not progress):
        depth = store.depth_m(frame_id)[::pixel_step, ::pixel_step]
        valid = depth > 0
        points = transform_points(poses[frame_id], (rays[valid] * depth[valid, None]).astype(np.float64))
        keys.append(pack_keys(voxel_keys(points, voxel_m)))
        need = need_of(frame_id) if need_of is not None else None
        needs.append(
            np.ones(len(points)) if need is None else np.asarray(need, float)[::pixel_step, ::pixel_step][valid]
        )
        counts.append(len(points))
    every = np.concatenate(keys) if keys else np.zeros(0, np.int64)
    _, voxel = np.unique(every, return_inverse=True)
    rows = np.repeat(np.arange(len(frames)), counts)
    shape = (len(frames), int(voxel.max()) + 1 if voxel.size else 0)
    seen = sparse.csr_matrix((np.ones(len(rows)), (rows, voxel.ravel())), shape=shape)
    need = sparse.csr_matrix((np.concatenate(needs) if needs else np.zeros(0), (rows, voxel.ravel())), shape=shape)
    seen.sum_duplicates()
    need.sum_duplicates()
    return Footprints(frames, seen, need, stride)

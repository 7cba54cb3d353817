"""Voxelised global point cloud (paper 2, section 4): every frame's depth pixels are
back-projected with the camera poses and hashed into voxels of `voxel_size` metres.

The fusion keeps, for every fused pixel, which voxel it went into (`FusedPixels`): per-voxel
statistics of anything carried by pixels (class votes, log-probabilities, colours, ground truth)
are then one np.bincount over the fused pixels.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable

import numpy as np

from labelprop.config.mapping import MappingFeaturesConfig
from labelprop.geometry import Intrinsics, backproject, transform_points

_OFFSET = 1 << 20  # voxel coordinates are packed into one int64 key, 21 bits per axis


@dataclass
class FusedPixels:
    """The pixels fused into the map: pixel i of frame `frame[i]` at flat position `flat[i]`
    went into voxel `voxel[i]`. Voxels are numbered 0..n_voxels-1 in key order."""

    voxel_size: float
    frame: np.ndarray  # (P,) int32
    flat: np.ndarray  # (P,) int64 row-major pixel index
    voxel: np.ndarray  # (P,) int64
    keys: np.ndarray  # (V, 3) int64 integer voxel coordinates
    centroid: np.ndarray  # (V, 3) float32 mean of the fused points
    color: np.ndarray  # (V, 3) float32 mean RGB of the fused pixels, 0..255
    count: np.ndarray  # (V,) int64 pixels per voxel

    @property
    def n_voxels(self) -> int:
        return len(self.count)

    def pixels_of(self, frame: int) -> tuple[np.ndarray, np.ndarray]:
        """(flat pixel indices, voxels) of the pixels of one frame."""
        rows = np.flatnonzero(self.frame == frame)
        return self.flat[rows], self.voxel[rows]

    def sum(self, values: np.ndarray) -> np.ndarray:
        """Per-voxel sum of a per-fused-pixel quantity (P,) or (P, K)."""
        if values.ndim == 1:
            return np.bincount(self.voxel, weights=values, minlength=self.n_voxels)
        return np.stack(
            [np.bincount(self.voxel, weights=values[:, k], minlength=self.n_voxels) for k in range(values.shape[1])],
            axis=1,
        )

    def votes(self, labels: np.ndarray, n_labels: int) -> np.ndarray:
        """(V, n_labels) count of each label among a voxel's fused pixels."""
        return np.bincount(self.voxel * n_labels + labels.astype(np.int64), minlength=self.n_voxels * n_labels).reshape(
            self.n_voxels, n_labels
        )


def voxel_keys(points: np.ndarray, voxel_size: float) -> np.ndarray:
    """Integer voxel coordinates (N, 3) of world points."""
    return np.floor(points / voxel_size).astype(np.int64)


def pack_keys(keys: np.ndarray) -> np.ndarray:
    shifted = keys + _OFFSET
    if np.any(shifted < 0) or np.any(shifted >= 2 * _OFFSET):
        raise ValueError("points lie too far from the origin for the voxel hash; use a larger voxel_size")
    return (shifted[:, 0] << 42) | (shifted[:, 1] << 21) | shifted[:, 2]


def unpack_keys(packed: np.ndarray) -> np.ndarray:
    mask = (1 << 21) - 1
    return np.stack([(packed >> 42) & mask, (packed >> 21) & mask, packed & mask], axis=1) - _OFFSET


def fuse_frames(
    frames: Iterable[tuple[np.ndarray, np.ndarray, np.ndarray]],
    intr: Intrinsics,
    voxel_size: float,
    pixel_stride: int,
    features: MappingFeaturesConfig,
) -> FusedPixels:
    """frames: (color (H, W, 3) uint8, depth metres (H, W), camera-to-world pose) in order.
    Every `pixel_stride`-th pixel along rows and columns with depth in the features' range is fused."""
    sample = np.zeros((intr.height, intr.width), dtype=bool)
    sample[::pixel_stride, ::pixel_stride] = True
    frame_of, flat_of, packed, points, colors = [], [], [], [], []
    for index, (color, depth, pose) in enumerate(frames):
        valid = sample & (depth >= features.min_depth_m) & (depth <= features.max_depth_m)
        flat = np.flatnonzero(valid)
        world = transform_points(
            np.asarray(pose, dtype=np.float64), backproject(depth, intr).reshape(-1, 3)[flat].astype(np.float64)
        )
        frame_of.append(np.full(len(flat), index, dtype=np.int32))
        flat_of.append(flat)
        packed.append(pack_keys(voxel_keys(world, voxel_size)))
        points.append(world.astype(np.float32))
        colors.append(color.reshape(-1, 3)[flat])
    packed_all = np.concatenate(packed)
    unique, voxel = np.unique(packed_all, return_inverse=True)
    voxel = voxel.reshape(-1)
    count = np.bincount(voxel, minlength=len(unique))
    pts = np.concatenate(points).astype(np.float64)
    rgb = np.concatenate(colors).astype(np.float64)
    centroid = (
        np.stack([np.bincount(voxel, weights=pts[:, a], minlength=len(unique)) for a in range(3)], axis=1)
        / count[:, None]
    )
    mean_rgb = (
        np.stack([np.bincount(voxel, weights=rgb[:, a], minlength=len(unique)) for a in range(3)], axis=1)
        / count[:, None]
    )
    return FusedPixels(
        voxel_size,
        np.concatenate(frame_of),
        np.concatenate(flat_of),
        voxel.astype(np.int64),
        unpack_keys(unique),
        centroid.astype(np.float32),
        mean_rgb.astype(np.float32),
        count,
    )

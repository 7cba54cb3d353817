"""Pinhole camera geometry: back-projection, projection with a z-buffer, rigid transforms.

Conventions: OpenCV camera frame (x right, y down, z forward), depth is z in metres
(0 = no measurement), poses are 4x4 camera-to-world matrices.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Intrinsics:
    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float

    @property
    def matrix(self) -> np.ndarray:
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    def scaled(self, width: int, height: int) -> "Intrinsics":
        """The same camera at another resolution (pixel centres kept consistent)."""
        sx, sy = width / self.width, height / self.height
        return Intrinsics(
            width, height, self.fx * sx, self.fy * sy, (self.cx + 0.5) * sx - 0.5, (self.cy + 0.5) * sy - 0.5
        )


def pixel_grid(width: int, height: int) -> tuple[np.ndarray, np.ndarray]:
    """(u, v) float32 arrays of shape (H, W) holding each pixel's column and row."""
    u, v = np.meshgrid(np.arange(width, dtype=np.float32), np.arange(height, dtype=np.float32))
    return u, v


def backproject(depth_m: np.ndarray, intr: Intrinsics) -> np.ndarray:
    """Depth image (H, W) -> camera-frame points (H, W, 3); pixels without depth give z = 0."""
    u, v = pixel_grid(intr.width, intr.height)
    z = depth_m.astype(np.float32, copy=False)
    x = (u - intr.cx) * z / intr.fx
    y = (v - intr.cy) * z / intr.fy
    return np.stack([x, y, z], axis=-1)


def transform_points(transform: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Apply a 4x4 rigid transform to points of shape (..., 3)."""
    rotation = transform[:3, :3].astype(points.dtype, copy=False)
    translation = transform[:3, 3].astype(points.dtype, copy=False)
    return points @ rotation.T + translation


def quaternion_matrix(qx: float, qy: float, qz: float, qw: float) -> np.ndarray:
    """(3, 3) rotation of a quaternion (x, y, z, w; normalised here), with the products in the
    order SciPy's Rotation.from_quat(...).as_matrix() takes them, so the matrix is the same to the
    bit (tests/test_geometry.py): reading a trajectory is in every propagation job, and importing
    scipy.spatial for it cost each job about half a second."""
    norm = math.sqrt(qx * qx + qy * qy + qz * qz + qw * qw)
    x, y, z, w = qx / norm, qy / norm, qz / norm, qw / norm
    x2, y2, z2, w2 = x * x, y * y, z * z, w * w
    xy, zw, xz, yw, yz, xw = x * y, z * w, x * z, y * w, y * z, x * w
    return np.array(
        [
            [x2 - y2 - z2 + w2, 2 * (xy - zw), 2 * (xz + yw)],
            [2 * (xy + zw), -x2 + y2 - z2 + w2, 2 * (yz - xw)],
            [2 * (xz - yw), 2 * (yz + xw), -x2 - y2 + z2 + w2],
        ]
    )


def invert_rigid(transform: np.ndarray) -> np.ndarray:
    inverse = np.eye(4)
    rotation = transform[:3, :3]
    inverse[:3, :3] = rotation.T
    inverse[:3, 3] = -rotation.T @ transform[:3, 3]
    return inverse


def relative_pose(source_to_world: np.ndarray, target_to_world: np.ndarray) -> np.ndarray:
    """Transform taking points from the source camera frame into the target camera frame."""
    return invert_rigid(target_to_world) @ source_to_world


def project(points: np.ndarray, intr: Intrinsics, min_depth: float = 1e-6):
    """Camera-frame points (N, 3) -> (index, u, v, z) of the points that land in the image.

    `index` says which input points they were; (u, v) are integer pixel coordinates of the
    pixel containing the projection (rounded to the nearest pixel centre), z their depth.
    """
    z = points[:, 2]
    front = z > min_depth
    index = np.flatnonzero(front)
    zf = z[front]
    u = np.floor(points[front, 0] * intr.fx / zf + intr.cx + 0.5).astype(np.int64)
    v = np.floor(points[front, 1] * intr.fy / zf + intr.cy + 0.5).astype(np.int64)
    inside = (u >= 0) & (u < intr.width) & (v >= 0) & (v < intr.height)
    return index[inside], u[inside], v[inside], zf[inside]


def zbuffer(u: np.ndarray, v: np.ndarray, z: np.ndarray, intr: Intrinsics) -> tuple[np.ndarray, np.ndarray]:
    """Nearest point per pixel: returns (depth image with inf where empty, winner index per pixel or -1).

    The winner index refers to positions in the (u, v, z) arrays, so values carried by the
    points can be splatted with `values[winner]`.
    """
    n_pixels = intr.width * intr.height
    flat = v * intr.width + u
    depth = np.full(n_pixels, np.inf, dtype=z.dtype)
    np.minimum.at(depth, flat, z)
    # among the points at a pixel's nearest depth the first one wins, as a stable sort would pick
    nearest = np.flatnonzero(z == depth[flat])
    winner = np.full(n_pixels, len(z), dtype=np.int64)
    np.minimum.at(winner, flat[nearest], nearest)
    winner[winner == len(z)] = -1
    return depth.astype(np.float32, copy=False).reshape(intr.height, intr.width), winner.reshape(
        intr.height, intr.width
    )

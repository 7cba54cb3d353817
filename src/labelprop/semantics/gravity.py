"""Gravity direction of a single RGB-D image (Gupta, Arbelaez and Malik, CVPR 2013), for frames
without poses such as NYU Depth v2's labelled images.

Indoor surfaces are mostly horizontal (floor, table tops: normals parallel to gravity) or
vertical (walls, cabinet fronts: normals perpendicular to it). Starting from the camera's own
up axis, each round keeps the normals within `angle` of parallel or of perpendicular to the
current estimate and takes the direction g minimising

    sum_parallel sin^2(n, g) + sum_perpendicular cos^2(n, g) = g^T (A_perp - A_par) g + const,

with A = sum n n^T: the eigenvector of the smallest eigenvalue. Rounds tighten the angle
(45 then 15 degrees in the paper).
"""

from __future__ import annotations

import numpy as np

CAMERA_UP = np.array([0.0, -1.0, 0.0])  # image rows grow downwards: camera -y is up for an upright camera


def gravity_up(normals: np.ndarray, angles_deg=(45.0, 15.0), rounds: int = 3, initial=CAMERA_UP) -> np.ndarray:
    """Unit up vector in camera coordinates from (N, 3) unit surface normals (zero rows ignored)."""
    normals = np.asarray(normals, dtype=np.float64).reshape(-1, 3)
    normals = normals[np.linalg.norm(normals, axis=1) > 0.5]
    up = np.asarray(initial, dtype=np.float64) / np.linalg.norm(initial)
    for angle in angles_deg:
        threshold = np.sin(np.radians(angle))
        for _ in range(rounds):
            cosine = np.abs(normals @ up)
            parallel = normals[np.sqrt(np.maximum(1.0 - cosine**2, 0.0)) < threshold]
            perpendicular = normals[cosine < threshold]
            if len(parallel) + len(perpendicular) < 3:
                return up
            matrix = perpendicular.T @ perpendicular - parallel.T @ parallel
            candidate = np.linalg.eigh(matrix)[1][:, 0]
            candidate *= np.sign(candidate @ up) or 1.0
            if np.allclose(candidate, up, atol=1e-9):
                break
            up = candidate
    return up


def gravity_aligned_pose(up: np.ndarray) -> np.ndarray:
    """Camera-to-world 4x4 rotation whose world +z is `up` (camera coordinates) and whose world x
    follows the camera's x axis: the frame the segment features expect."""
    z = np.asarray(up, dtype=np.float64) / np.linalg.norm(up)
    x = np.array([1.0, 0.0, 0.0]) - z[0] * z
    if np.linalg.norm(x) < 1e-6:  # looking straight up or down: any horizontal axis will do
        x = np.array([0.0, 0.0, 1.0]) - z[2] * z
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    pose = np.eye(4)
    pose[:3, :3] = np.stack([x, y, z])
    return pose

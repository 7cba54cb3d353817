"""Camera-to-world trajectories in the TUM RGB-D text format.

One line per pose: `timestamp tx ty tz qx qy qz qw`, quaternion Hamilton with w last.
Reading validates every pose (finite, unit quaternion) so later geometry never sees NaNs, and
every timestamp (unique: poses are matched to frames by time, so a repeated time makes that
match ambiguous).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from labelprop.errors import InputError
from labelprop.geometry import quaternion_matrix
from labelprop.io.atomic import atomic_write_text


def check_rigid(matrix: np.ndarray, where: str | Path | None = None, tol: float = 1e-4) -> None:
    """Raise InputError unless `matrix` is a finite 4x4 rigid transform (rotation + translation)."""
    matrix = np.asarray(matrix, dtype=float)
    if matrix.shape != (4, 4):
        raise InputError(where, f"pose must be 4x4, found shape {matrix.shape}")
    if not np.all(np.isfinite(matrix)):
        raise InputError(where, "pose contains NaN or infinite values")
    rotation = matrix[:3, :3]
    if not np.allclose(rotation.T @ rotation, np.eye(3), atol=tol) or np.linalg.det(rotation) < 0:
        raise InputError(where, "pose rotation is not orthonormal with determinant +1 (not a rigid transform)")
    if not np.allclose(matrix[3], [0, 0, 0, 1], atol=tol):
        raise InputError(where, f"pose last row must be 0 0 0 1, found {matrix[3].tolist()}")


def pose_to_tum(pose: np.ndarray) -> np.ndarray:
    """4x4 camera-to-world -> (tx, ty, tz, qx, qy, qz, qw)."""
    from scipy.spatial.transform import Rotation  # here: every job imports io, few convert poses

    quat = Rotation.from_matrix(pose[:3, :3]).as_quat()  # x, y, z, w
    return np.concatenate([pose[:3, 3], quat])


def tum_to_pose(values: np.ndarray) -> np.ndarray:
    pose = np.eye(4)
    pose[:3, :3] = quaternion_matrix(*(float(v) for v in values[3:7]))
    pose[:3, 3] = values[:3]
    return pose


def write_tum_poses(path: str | Path, timestamps, poses) -> None:
    lines = ["# timestamp tx ty tz qx qy qz qw (camera-to-world)"]
    for stamp, pose in zip(timestamps, poses, strict=True):
        check_rigid(pose, path)
        values = pose_to_tum(np.asarray(pose, dtype=float))
        lines.append(f"{stamp:.6f} " + " ".join(f"{v:.9f}" for v in values))
    atomic_write_text(path, "\n".join(lines) + "\n")


def read_tum_poses(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """Return (timestamps (N,), poses (N, 4, 4)); raise InputError naming the line on bad input."""
    path = Path(path)
    if not path.is_file():
        raise InputError(path, "pose file is missing")
    stamps, poses, line_of = [], [], {}
    for number, line in enumerate(path.read_text().splitlines(), start=1):
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        fields = line.split()
        if len(fields) != 8:
            raise InputError(
                path, f"line {number}: expected 8 values 'timestamp tx ty tz qx qy qz qw', found {len(fields)}"
            )
        try:
            values = np.array([float(v) for v in fields])
        except ValueError as exc:
            raise InputError(path, f"line {number}: not a number ({exc})") from exc
        if not np.all(np.isfinite(values)):
            raise InputError(path, f"line {number}: pose contains NaN or infinite values")
        norm = np.linalg.norm(values[4:8])
        if abs(norm - 1.0) > 1e-3:
            raise InputError(path, f"line {number}: quaternion norm is {norm:.4f}, not 1 (not a rotation)")
        if values[0] in line_of:
            raise InputError(
                path,
                f"line {number}: timestamp {fields[0]} repeats line {line_of[values[0]]}: every pose needs its "
                "own time (a trajectory written twice into one file?); remove the repeated lines",
            )
        line_of[values[0]] = number
        stamps.append(values[0])
        poses.append(tum_to_pose(values[1:]))
    if not poses:
        raise InputError(path, "pose file holds no poses")
    return np.array(stamps), np.stack(poses)

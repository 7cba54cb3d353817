"""Small text files of camera parameters: 3x3 intrinsic matrices and pose matrices."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from labelprop.errors import InputError


def read_numbers(path: Path, what: str) -> np.ndarray:
    """All whitespace-separated numbers of a text file, as float64."""
    path = Path(path)
    if not path.is_file():
        raise InputError(path, f"{what} file is missing")
    try:
        values = np.array(path.read_text().split(), dtype=float)
    except ValueError as exc:
        raise InputError(path, f"{what} file holds something that is not a number ({exc})") from exc
    if not np.all(np.isfinite(values)):
        raise InputError(path, f"{what} file contains NaN or infinite values")
    return values


def read_intrinsic_matrix(path: Path) -> tuple[float, float, float, float]:
    """(fx, fy, cx, cy) from a row-major 3x3 K = [[fx 0 cx] [0 fy cy] [0 0 1]]."""
    values = read_numbers(path, "intrinsics")
    if values.size != 9:
        raise InputError(path, f"expected a 3x3 intrinsic matrix (9 numbers), found {values.size}")
    k = values.reshape(3, 3)
    if not np.allclose(k[2], [0, 0, 1]) or abs(k[1, 0]) > 1e-9:
        raise InputError(path, f"not a row-major pinhole matrix [[fx 0 cx] [0 fy cy] [0 0 1]]: {k.tolist()}")
    return float(k[0, 0]), float(k[1, 1]), float(k[0, 2]), float(k[1, 2])


def nearest_rigid(matrix: np.ndarray, where=None, tol: float = 1e-2) -> np.ndarray:
    """The rigid transform nearest to a 3x4 or 4x4 pose (rotation re-orthonormalised by SVD).

    Poses from tracking (KinectFusion, SfM) are stored in text with a little drift off SO(3);
    more than `tol` is not drift but a wrong file, and is an error.
    """
    matrix = np.asarray(matrix, dtype=float)
    if matrix.shape == (3, 4):
        matrix = np.vstack([matrix, [0.0, 0.0, 0.0, 1.0]])
    if matrix.shape != (4, 4):
        raise InputError(where, f"pose must be 3x4 or 4x4, found shape {matrix.shape}")
    if not np.all(np.isfinite(matrix)):
        raise InputError(where, "pose contains NaN or infinite values")
    if not np.allclose(matrix[3], [0, 0, 0, 1], atol=1e-6):
        raise InputError(where, f"pose last row must be 0 0 0 1, found {matrix[3].tolist()}")
    u, _, vt = np.linalg.svd(matrix[:3, :3])
    rotation = u @ vt
    if np.linalg.det(rotation) < 0 or np.abs(rotation - matrix[:3, :3]).max() > tol:
        raise InputError(where, "pose rotation is not a rotation matrix (not orthonormal with determinant +1)")
    rigid = matrix.copy()
    rigid[:3, :3] = rotation
    return rigid

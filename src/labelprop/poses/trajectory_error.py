"""Trajectory error against ground truth with evo: ATE after rigid alignment, and RPE per frame.

ATE: the estimate is aligned to the ground truth by the least-squares rigid motion (Umeyama, no
scale: RGB-D odometry has metric scale), then the RMSE of the position differences is taken.
RPE: the error of the relative motion between frames `delta` apart (translation in metres,
rotation in degrees), one value per frame pair; it measures drift rate, independent of alignment.
"""

from __future__ import annotations

import copy

import numpy as np
from evo.core import metrics
from evo.core.trajectory import PoseTrajectory3D

from labelprop.errors import InputError
from labelprop.poses.rigid import nearest_rigid


def _trajectory(timestamps, poses) -> PoseTrajectory3D:
    return PoseTrajectory3D(poses_se3=[nearest_rigid(p) for p in poses], timestamps=np.asarray(timestamps, dtype=float))


def path_length(poses: np.ndarray) -> float:
    positions = np.asarray(poses)[:, :3, 3]
    return float(np.linalg.norm(np.diff(positions, axis=0), axis=1).sum())


def trajectory_error(timestamps, estimated: np.ndarray, reference: np.ndarray, delta: int = 1) -> dict:
    """ATE RMSE (m, after alignment), RPE translation (m) and rotation (deg) per frame pair, path length."""
    estimated, reference = np.asarray(estimated), np.asarray(reference)
    if estimated.shape != reference.shape or estimated.ndim != 3 or len(estimated) != len(timestamps):
        raise InputError(
            None,
            f"trajectories differ in length: {len(estimated)} estimated vs "
            f"{len(reference)} reference poses (one per frame needed)",
        )
    ref = _trajectory(timestamps, reference)
    est = _trajectory(timestamps, estimated)
    aligned = copy.deepcopy(est)
    if len(reference) >= 3:  # fewer poses cannot fix an alignment: compare them as anchored
        aligned.align(ref, correct_scale=False)
    ape = metrics.APE(metrics.PoseRelation.translation_part)
    ape.process_data((ref, aligned))
    out = {
        "frames": int(len(reference)),
        "path_length_m": path_length(reference),
        "ate_rmse_m": float(ape.get_statistic(metrics.StatisticsType.rmse)),
        "ate_max_m": float(ape.get_statistic(metrics.StatisticsType.max)),
        "ate_errors_m": ape.error.tolist(),
    }
    if len(reference) > delta:
        for name, relation in (
            ("trans", metrics.PoseRelation.translation_part),
            ("rot", metrics.PoseRelation.rotation_angle_deg),
        ):
            rpe = metrics.RPE(relation, delta=delta, delta_unit=metrics.Unit.frames, all_pairs=False)
            rpe.process_data((ref, est))
            unit = "m" if name == "trans" else "deg"
            out[f"rpe_{name}_rmse_{unit}"] = float(rpe.get_statistic(metrics.StatisticsType.rmse))
            out[f"rpe_{name}_{unit}"] = rpe.error.tolist()
    out["ate_percent_of_path"] = (
        100.0 * out["ate_rmse_m"] / out["path_length_m"] if out["path_length_m"] > 0 else float("nan")
    )
    return out

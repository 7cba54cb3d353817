"""Trajectory error per sequence (JSON) and over all sequences (tables/poses.{csv,md})."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd

from labelprop.errors import InputError
from labelprop.io import FrameStore, atomic_write_text, read_tum_poses
from labelprop.io.artifacts import read_json
from labelprop.io.tables import write_table
from labelprop.poses.trajectory_error import trajectory_error

SUMMARY_KEYS = (
    "frames",
    "path_length_m",
    "ate_rmse_m",
    "ate_percent_of_path",
    "ate_max_m",
    "rpe_trans_rmse_m",
    "rpe_rot_rmse_deg",
)


def sequence_errors(store: FrameStore, pose_files: dict, status_files: dict, delta: int = 1):
    """(errors {method: metrics or None without gt}, trajectories {'gt'|method: (N, 4, 4)})."""
    trajectories, errors = {}, {}
    gt = None
    if store.meta.has_poses:
        poses = store.poses_gt()
        gt = np.stack([poses[f] for f in store.frame_ids])
        trajectories["gt"] = gt
    for method, path in pose_files.items():
        stamps, estimated = read_tum_poses(path)
        if len(estimated) != len(store.frame_ids):
            raise InputError(
                path,
                f"{len(estimated)} poses for {len(store.frame_ids)} frames of {store.name}: re-run the poses stage",
            )
        trajectories[method] = estimated
        status = read_json(status_files[method], "pose estimation status", "poses_estimate")
        counts = status["counts"]
        flagged = sum(counts.get(k, 0) for k in ("insufficient_depth", "identical_frame", "tracking_lost"))
        entry = {
            "counts": counts,
            "guessed_frames": flagged,
            "icp_frames": counts.get("icp", 0),
            "anchor": status["anchor"],
        }
        if gt is not None:
            entry.update(trajectory_error(stamps, estimated, gt, delta))
        errors[method] = entry
    return errors, trajectories


def write_errors(errors: dict, path: str | Path) -> None:
    atomic_write_text(path, json.dumps(errors, indent=1) + "\n")


def poses_table(sequences: list[str], error_files: list[str | Path], csv_path, md_path) -> pd.DataFrame:
    rows = []
    for sequence, path in zip(sequences, error_files, strict=True):
        for method, entry in read_json(path, "trajectory errors", "poses_error").items():
            row = {"sequence": sequence, "method": method}
            row.update({k: entry.get(k, np.nan) for k in SUMMARY_KEYS})
            row["guessed_frames"] = entry["guessed_frames"]
            row["icp_frames"] = entry["icp_frames"]
            rows.append(row)
    frame = pd.DataFrame(rows)
    if not frame.empty:
        totals = []
        for method, group in frame.groupby("method", sort=False):
            path = group["path_length_m"].sum()
            totals.append(
                {
                    "sequence": "all (mean)",
                    "method": method,
                    "frames": group["frames"].sum(),
                    "path_length_m": path,
                    "ate_rmse_m": group["ate_rmse_m"].mean(),
                    "ate_percent_of_path": 100.0 * group["ate_rmse_m"].sum() / path if path > 0 else np.nan,
                    "ate_max_m": group["ate_max_m"].max(),
                    "rpe_trans_rmse_m": group["rpe_trans_rmse_m"].mean(),
                    "rpe_rot_rmse_deg": group["rpe_rot_rmse_deg"].mean(),
                    "guessed_frames": group["guessed_frames"].sum(),
                    "icp_frames": group["icp_frames"].sum(),
                }
            )
        frame = pd.concat([frame, pd.DataFrame(totals)], ignore_index=True)
    notes = (
        "ATE: RMSE of camera positions after the least-squares rigid alignment (Umeyama, no scale) to ground truth; "
        "ate_percent_of_path relates it to the ground-truth path length ('all' row: summed ATE over summed path). "
        "RPE: RMSE of the relative motion error between consecutive frames. guessed_frames: frames whose pose is the "
        "constant-velocity guess (too little depth, repeated frame, tracking lost); icp_frames: RANSAC failed, ICP "
        "took over. Neither paper reports a trajectory error (paper 2 uses its poses without evaluating them)."
    )
    write_table(frame, csv_path, md_path, title="Camera trajectory error against ground truth", notes=notes)
    return frame


def trajectory_error_note(method: str, error_files) -> str | None:
    """The sentence a table that propagated from `method`'s poses states about them: their error
    against the ground-truth trajectory over the sequences (each poses_error file's entry of
    `method`), or None where there is nothing to state (ground-truth poses themselves, or a
    sequence without ground truth to measure against)."""
    if method == "gt" or not error_files:
        return None
    rmse, share = [], []
    for path in error_files:
        entry = read_json(path, "trajectory errors", "poses_error").get(method)
        if entry is None or entry.get("ate_rmse_m") is None:
            return None
        rmse.append(100.0 * float(entry["ate_rmse_m"]))
        share.append(float(entry["ate_percent_of_path"]))
    return (
        f"Their error against the ground-truth trajectory (tables/poses.md): ATE RMSE median {np.median(rmse):.2f} cm "
        f"({min(rmse):.2f} to {max(rmse):.2f} cm over {len(rmse)} sequences), median {np.median(share):.2f} % of the "
        "path length."
    )

"""Camera poses for propagation: a TUM trajectory matched to the frame store's frames by timestamp."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from labelprop.io import FrameStore, read_tum_poses


def poses_by_frame(path: str | Path, store: FrameStore, tolerance_s: float = 1e-4) -> dict[str, np.ndarray]:
    """frame id -> camera-to-world pose, for the frames whose timestamp the file holds."""
    stamps, poses = read_tum_poses(path)
    frame_stamps = np.asarray(store.meta.timestamps, dtype=float)
    order = np.argsort(stamps)
    stamps, poses = stamps[order], poses[order]
    at = np.clip(np.searchsorted(stamps, frame_stamps), 1, max(1, len(stamps) - 1))
    result = {}
    for i, frame_id in enumerate(store.frame_ids):
        for j in {at[i] - 1, min(at[i], len(stamps) - 1)}:
            if j >= 0 and abs(stamps[j] - frame_stamps[i]) <= tolerance_s:
                result[frame_id] = poses[j]
                break
    return result

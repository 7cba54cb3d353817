"""Open3D's parallel loops run on its own thread pool, which ignores OMP_NUM_THREADS: RANSAC
then draws its samples in an order that depends on scheduling, and results differ run to run.
Stages that need Open3D's answers to be reproducible call `single_threaded()` first."""

from __future__ import annotations

import open3d as o3d


def single_threaded() -> None:
    """Run Open3D's parallel loops on one thread (process-wide; idempotent)."""
    o3d.utility.set_max_threads(1)

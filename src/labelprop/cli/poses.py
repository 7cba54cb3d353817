"""Camera poses of a sequence for the command line: the recording's own, else the workflow's estimate."""

from __future__ import annotations

import numpy as np

from labelprop.cli.project import Project
from labelprop.cli.workflow import run_workflow
from labelprop.io import FrameStore
from labelprop.propagation.frame_poses import poses_by_frame


def sequence_poses(project: Project, config: dict, store: FrameStore, cores: int = 2) -> dict[str, np.ndarray]:
    """frame id -> camera-to-world; estimates them with the workflow's poses rule (cached) when
    the recording has none."""
    if store.meta.has_poses and config["poses"]["method"] == "gt":
        return store.poses_gt()
    path = project.poses(config)
    if not path.is_file():
        print(f"{store.name}: estimating camera poses ({config['poses']['method']}) with the workflow")
        run_workflow(project, [path], cores=cores)
    return poses_by_frame(path, store)

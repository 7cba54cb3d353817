"""Where the real sample data is: 7-Scenes redkitchen frames and the datasets' format samples.

Real-data tests and benchmarks read a folder holding `7scenes-redkitchen/` and
`format-samples/`. It is `$LABELPROP_SHARED_DATA` when that is set (an explicit setting wins,
even when it points nowhere, so a wrong path is reported instead of silently replaced), else
`<project>/../shared/data` (development machines). The data is never in the repository, so
whoever looks it up must cope with its absence: `find_shared_data` says where it looked.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Mapping

ENV_VAR = "LABELPROP_SHARED_DATA"
PROJECT_ROOT = Path(__file__).resolve().parents[2]  # src/labelprop/shared_data.py -> the checkout
REDKITCHEN = ("7scenes-redkitchen", "data")  # 1000 Kinect frames with KinectFusion poses
FORMAT_SAMPLES = ("format-samples", "rgbd", "other_formats")  # one depth file per dataset encoding


class SharedDataMissing(FileNotFoundError):
    """The sample data is not on this machine; the message says where it was looked for."""


def shared_data_root(environ: Mapping[str, str] | None = None, project_root: Path | None = None) -> Path:
    """$LABELPROP_SHARED_DATA if set, else <project>/../shared/data."""
    environ = os.environ if environ is None else environ
    if environ.get(ENV_VAR):
        return Path(environ[ENV_VAR])
    return Path(project_root or PROJECT_ROOT).parent / "shared" / "data"


def find_shared_data(*parts: str, environ: Mapping[str, str] | None = None, project_root: Path | None = None) -> Path:
    """The folder <shared data>/<parts...>; SharedDataMissing when it is absent."""
    environ = os.environ if environ is None else environ
    root = shared_data_root(environ, project_root)
    path = root.joinpath(*parts)
    if path.is_dir():
        return path
    if environ.get(ENV_VAR):
        where = f"{ENV_VAR}={root}"
    else:
        where = f"{root} ({ENV_VAR} is not set)"
    raise SharedDataMissing(
        f"real sample data {'/'.join(parts) or 'folder'} not found under {where}: set {ENV_VAR} "
        "to a folder holding 7scenes-redkitchen/ and format-samples/"
    )

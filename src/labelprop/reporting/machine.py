"""What machine a run ran on: the CPU, the vector instructions the numeric code may use, and the
numeric libraries' builds and versions.

Tables are byte-identical run to run on one machine, but float rounding in vectorised code
(numpy's SIMD loops, OpenBLAS's kernels, oneDNN in torch) differs between CPUs, and SegNet's
training amplifies it, so a number is only reproducible together with the machine that made it.
The summary page records this beside the commit.
"""

from __future__ import annotations

import os
import platform
from importlib import metadata
from pathlib import Path

LIBRARIES = (
    "numpy",
    "scipy",
    "torch",
    "open3d-cpu",
    "opencv-python-headless",
    "scikit-image",
    "scikit-learn",
    "numba",
    "pydensecrf2",
)
# settings that steer the numeric libraries onto other code paths
CODE_PATH_VARIABLES = ("OPENBLAS_CORETYPE", "NPY_DISABLE_CPU_FEATURES", "ONEDNN_MAX_CPU_ISA", "MKL_CBWR")


def cpu_model(cpuinfo: str | Path = "/proc/cpuinfo") -> str:
    """The CPU's model name (Linux), else what platform says."""
    try:
        for line in Path(cpuinfo).read_text().splitlines():
            if line.split(":")[0].strip() in ("model name", "Model"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine() or "unknown"


def numpy_simd() -> list[str]:
    """The SIMD extensions numpy found on this CPU and may dispatch to (its baseline included)."""
    from numpy._core._multiarray_umath import __cpu_features__

    return [name for name, present in __cpu_features__.items() if present]


def blas_builds() -> list[str]:
    """'openblas 0.3.31 (Haswell kernels)' for each BLAS/OpenMP library numpy and torch loaded."""
    import numpy  # noqa: F401  (loads its BLAS)
    from threadpoolctl import threadpool_info

    return [
        f"{info['internal_api']} {info.get('version') or '?'}"
        + (f" ({info['architecture']} kernels)" if info.get("architecture") else "")
        for info in threadpool_info()
    ]


def library_versions(names=LIBRARIES) -> dict[str, str]:
    versions = {}
    for name in names:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            continue
    return versions


def machine_description(environ=None) -> dict:
    """Everything machine_markdown prints, as plain data (also for a test)."""
    environ = os.environ if environ is None else environ
    return {
        "cpu": cpu_model(),
        "architecture": platform.machine(),
        "simd": numpy_simd(),
        "blas": blas_builds(),
        "libraries": library_versions(),
        "code_path_settings": {name: environ[name] for name in CODE_PATH_VARIABLES if environ.get(name)},
    }


def machine_markdown(machine: dict) -> list[str]:
    """The summary page's lines about the machine."""
    settings = ", ".join(f"`{k}={v}`" for k, v in machine["code_path_settings"].items()) or "none"
    return [
        f"- machine: {machine['cpu']} ({machine['architecture']}); "
        f"numpy's SIMD: {', '.join(machine['simd']) or 'none'}",
        f"- numeric builds: {'; '.join(machine['blas']) or 'no BLAS found'}; code-path settings: {settings}",
        "- libraries: " + ", ".join(f"{name} {version}" for name, version in machine["libraries"].items()),
    ]

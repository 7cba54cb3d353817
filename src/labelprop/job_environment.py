"""The environment every workflow job inherits: its numerical libraries' thread counts and glibc's
malloc thresholds.

Jobs run side by side, one core each unless a rule declares more threads: numerical libraries
must not start a thread per core in every job. LABELPROP_THREADS=N gives every job N OpenMP, BLAS
(OpenBLAS, MKL), OpenCV and numba (the dense CRF's lattice) threads instead; tables do not depend
on it (tests/test_reproducible.py). Values inherited from the shell are replaced, not kept.
torch's thread count is segnet.num_threads (a config key, in SegNet's params): SegNet's weights
depend on it, so it belongs to the experiment, not to the machine. Open3D sizes its own (oneTBB)
thread pool and ignores all of these (docs/reproducibility.md).

This module imports nothing numerical, so the workflow can set the variables before any such
library is loaded.
"""

from __future__ import annotations

import os
from collections.abc import MutableMapping

THREAD_VARIABLES = (
    "OMP_NUM_THREADS",
    "OPENBLAS_NUM_THREADS",
    "MKL_NUM_THREADS",
    "OPENCV_FOR_THREADS_NUM",
    "NUMBA_NUM_THREADS",
)


def job_threads(environ: MutableMapping[str, str] | None = None) -> str:
    """LABELPROP_THREADS as given ("" when unset: one thread of each library a job)."""
    threads = (os.environ if environ is None else environ).get("LABELPROP_THREADS", "").strip()
    if threads and not (threads.isdigit() and int(threads) > 0):
        raise ValueError(f"LABELPROP_THREADS must be a positive whole number of threads, found {threads!r}")
    return threads


def set_job_environment(environ: MutableMapping[str, str] | None = None) -> str:
    """Set every thread variable to LABELPROP_THREADS (or 1) and add the malloc tunables that keep
    freed memory for reuse (labelprop.memory; tunables the shell already sets are kept). Returns
    LABELPROP_THREADS as given."""
    environ = os.environ if environ is None else environ
    threads = job_threads(environ)
    for variable in THREAD_VARIABLES:
        environ[variable] = threads or "1"
    from labelprop.memory import with_malloc_tunables  # loads numpy: after the thread variables

    environ["GLIBC_TUNABLES"] = with_malloc_tunables(environ.get("GLIBC_TUNABLES"))
    return threads

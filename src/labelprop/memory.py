"""Freed memory kept for reuse: the allocator setting every job and benchmark runs with; and
large arrays kept off huge pages where touching them first is slow.

Per-frame stages allocate and free the same large arrays frame after frame (a CRF move's pair
arrays, SegNet's activations). glibc hands blocks above its mmap threshold back to the kernel on
free, so each new frame page-faults them in again: on the default decode that is about half a
million faults and a third of the CPU time. Raising the mmap and trim thresholds keeps those
blocks in the process for reuse. Values computed are unaffected; peak memory stays what the
largest frame needs.
"""

from __future__ import annotations

import ctypes
import ctypes.util
from contextlib import contextmanager

try:
    from numpy._core.multiarray import _set_madvise_hugepage
except ImportError:  # a numpy without the switch: nothing to turn off

    def _set_madvise_hugepage(enabled: bool) -> bool:
        return False


KEEP_BYTES = 1 << 30
# the same setting as glibc tunables, for child processes (the Snakefile's jobs)
MALLOC_TUNABLES = f"glibc.malloc.mmap_threshold={KEEP_BYTES}:glibc.malloc.trim_threshold={KEEP_BYTES}"


def with_malloc_tunables(current: str | None) -> str:
    """A GLIBC_TUNABLES value with ours added; tunables already set (by the user) are kept."""
    given = [t for t in (current or "").split(":") if t]
    names = {t.split("=", 1)[0] for t in given}
    ours = [t for t in MALLOC_TUNABLES.split(":") if t.split("=", 1)[0] not in names]
    return ":".join(given + ours)


def keep_freed_memory(limit: int = KEEP_BYTES) -> bool:
    """The same for this process, through mallopt (process-wide, idempotent). False where the
    C library is not glibc."""
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
        m_trim_threshold, m_mmap_threshold = -1, -3
        return bool(libc.mallopt(m_mmap_threshold, limit)) and bool(libc.mallopt(m_trim_threshold, limit))
    except (OSError, AttributeError):
        return False


@contextmanager
def without_huge_page_advice():
    """numpy arrays allocated inside are not advised into transparent huge pages.

    numpy asks the kernel for huge pages on every array of 4 MiB or more. Where the kernel
    grants them only on that advice and compacts memory to find them (THP `madvise` with
    `defrag` on `madvise`, a common default), the first write to a fresh 400 MB array took 3.2 s
    instead of 0.13 s on the benchmark machine: more than the dense CRF's whole mean field.
    Values are unaffected."""
    previous = _set_madvise_hugepage(False)
    try:
        yield
    finally:
        _set_madvise_hugepage(previous)

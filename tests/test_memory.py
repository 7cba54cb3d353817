"""The allocator setting of every job: freed blocks are kept, not page-faulted in again."""

import os
import subprocess
import sys

from labelprop.memory import MALLOC_TUNABLES, with_malloc_tunables

# a per-frame loop in miniature: arrays of a few MB, sizes changing a little from frame to
# frame, allocated and freed 50 times; prints the page faults it took
FAULTS = """
import resource, numpy as np
before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
for i in range(50):
    a, b = np.ones(600_000 + 1000 * (i % 7)), np.ones(300_000 + 500 * (i % 5))
    c = a[: len(b)] * b
    del a, b, c
print(resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before)
"""


def page_faults(tunables):
    env = {k: v for k, v in os.environ.items() if k != "GLIBC_TUNABLES"}
    if tunables:
        env["GLIBC_TUNABLES"] = tunables
    return int(
        subprocess.run([sys.executable, "-c", FAULTS], env=env, capture_output=True, text=True, check=True).stdout
    )


def test_users_tunables_are_kept_and_ours_added():
    assert with_malloc_tunables(None) == MALLOC_TUNABLES
    mine = with_malloc_tunables("glibc.malloc.trim_threshold=5:glibc.cpu.x86_shstk=off")
    assert mine.split(":")[:2] == ["glibc.malloc.trim_threshold=5", "glibc.cpu.x86_shstk=off"]
    assert mine.count("trim_threshold") == 1 and "glibc.malloc.mmap_threshold=" in mine


def test_freed_arrays_are_reused_instead_of_faulted_in_again():
    default, kept = page_faults(None), page_faults(MALLOC_TUNABLES)
    assert kept < default / 3

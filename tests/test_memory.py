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


def huge_page_kib(array) -> int:
    """AnonHugePages of the mapping holding the array's data, from /proc/self/smaps."""
    address, found = array.ctypes.data, None
    with open("/proc/self/smaps") as smaps:
        for line in smaps:
            head = line.split()[0]
            if "-" in head and all(c in "0123456789abcdef-" for c in head):
                low, high = (int(x, 16) for x in head.split("-"))
                found = low <= address < high
            elif found and line.startswith("AnonHugePages:"):
                return int(line.split()[1])
    raise AssertionError("the array's mapping is not in smaps")


def test_arrays_made_without_huge_page_advice_get_small_pages_and_the_setting_comes_back():
    import numpy as np
    from numpy._core.multiarray import _set_madvise_hugepage

    from labelprop.memory import without_huge_page_advice

    before = _set_madvise_hugepage(True)
    try:
        with without_huge_page_advice():
            assert _set_madvise_hugepage(False) is False  # off inside
            plain = np.ones(64 << 17)  # 64 MiB, touched
        assert _set_madvise_hugepage(True) is True  # on again after
        try:
            mode = open("/sys/kernel/mm/transparent_hugepage/enabled").read()
        except OSError:
            mode = ""
        if "[madvise]" in mode:  # huge pages come only on advice
            assert huge_page_kib(plain) == 0
    finally:
        _set_madvise_hugepage(before)

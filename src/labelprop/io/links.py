"""Hard links: a workflow output that holds files another output already has, without copying
their bytes (gathered keyframe stretches, a frame store that adds labels to rendered frames)."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

# Snakemake's marker of a directory output's time: each output keeps its own, or touching one
# output's marker would make the other look newer.
SNAKEMAKE_TIMESTAMP = ".snakemake_timestamp"


def link_or_copy(source: Path, target: Path) -> None:
    """A hard link (no bytes copied), or a copy where the file system refuses one."""
    try:
        os.link(source, target)
    except OSError:
        shutil.copyfile(source, target)


def link_tree(source: Path, target: Path) -> int:
    """Every file under `source` linked at the same place under `target` (folders made), but
    Snakemake's time marker; the number of files."""
    source, target = Path(source), Path(target)
    count = 0
    for folder, subfolders, files in os.walk(source):
        subfolders.sort()
        here = target / Path(folder).relative_to(source)
        here.mkdir(parents=True, exist_ok=True)
        for name in sorted(files):
            if name != SNAKEMAKE_TIMESTAMP:
                link_or_copy(Path(folder) / name, here / name)
                count += 1
    return count

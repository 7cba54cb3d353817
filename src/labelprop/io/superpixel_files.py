"""Superpixel file format: one compressed .npz per sequence, one uint16 id map per frame.

    <dir>/superpixels.npz   arrays named by frame id, (H, W) uint16, ids 0..n-1 per frame
    <dir>/summary.json      method, parameters, image size, superpixels per frame

Compact (a few tens of kB per frame) and read lazily, frame by frame.
"""

from __future__ import annotations

import json
import zipfile
from pathlib import Path

import numpy as np

from labelprop.errors import InputError
from labelprop.io.atomic import atomic_directory


def write_superpixels(out_dir: str | Path, segments: dict[str, np.ndarray], summary: dict) -> None:
    """Write every frame's map at once into `out_dir` (replaced whole, atomically)."""
    arrays = {}
    for frame_id, seg in segments.items():
        if seg.max(initial=0) > np.iinfo(np.uint16).max:
            raise ValueError(f"frame {frame_id}: {int(seg.max()) + 1} superpixels do not fit uint16")
        arrays[frame_id] = seg.astype(np.uint16)
    counts = {f: int(s.max()) + 1 for f, s in arrays.items()}
    with atomic_directory(out_dir) as tmp:
        np.savez_compressed(tmp / "superpixels.npz", **arrays)
        info = {**summary, "format": "npz of (H, W) uint16 superpixel ids per frame id", "count": counts}
        (tmp / "summary.json").write_text(json.dumps(info, indent=1) + "\n")


class SuperpixelMaps:
    """Lazy reader: maps[frame_id] -> (H, W) int32 ids; InputError names a missing or bad frame."""

    def __init__(self, directory: str | Path, size: tuple[int, int] | None = None):
        self.path = Path(directory) / "superpixels.npz"
        if not self.path.is_file():
            raise InputError(self.path, "superpixel file is missing: run the superpixels stage for this sequence")
        try:
            self._npz = np.load(self.path)
        except (OSError, ValueError, zipfile.BadZipFile) as exc:
            raise InputError(
                self.path, f"cannot be read as an .npz archive ({exc}); delete it and rerun the superpixels stage"
            ) from exc
        self.size = size

    @property
    def frame_ids(self) -> list[str]:
        return list(self._npz.files)

    def __getitem__(self, frame_id: str) -> np.ndarray:
        if frame_id not in self._npz.files:
            raise InputError(self.path, f"no superpixels for frame {frame_id}; rerun the superpixels stage")
        seg = self._npz[frame_id]
        if self.size is not None and seg.shape != (self.size[1], self.size[0]):
            raise InputError(
                self.path,
                f"frame {frame_id}: superpixels are {seg.shape[1]}x{seg.shape[0]}, "
                f"frames are {self.size[0]}x{self.size[1]}",
            )
        return seg.astype(np.int32)


def read_superpixels(directory: str | Path, size: tuple[int, int] | None = None) -> SuperpixelMaps:
    return SuperpixelMaps(directory, size)

"""The review page's frames, kept between builds: a frame's entry (its data URIs and figures) is
reused while the bytes of every file it is drawn from and the page's settings stay the same, so
the page that `labelprop run` builds after a new annotation re-encodes only the frames whose
labels changed. Keyed by content, not file times: the gather job links unchanged stretches'
files anew, and a copied project keeps its cache valid.

    <folder>/<frame id>.json   {"key": sha256 of the settings and the source files, "entry": {...}}
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

from labelprop.io import atomic_write_text

FORMAT = 1  # bump when an entry's content changes for the same inputs


def entry_key(settings: dict, files: list[Path]) -> str:
    """Digest of what a frame's entry is made from: the page's settings and the files' names and bytes."""
    digest = hashlib.sha256(json.dumps({"format": FORMAT, **settings}, sort_keys=True).encode())
    for path in files:
        data = path.read_bytes()
        digest.update(f"{path.name}\0{len(data)}\0".encode())
        digest.update(data)
    return digest.hexdigest()


class FrameCache:
    """Entries by frame id in `folder`; a missing, unreadable or stale file is a miss, never an error."""

    def __init__(self, folder: str | Path):
        self.folder = Path(folder)

    def get(self, frame_id: str, key: str) -> dict | None:
        try:
            stored = json.loads((self.folder / f"{frame_id}.json").read_text())
        except (OSError, ValueError):
            return None
        return stored.get("entry") if isinstance(stored, dict) and stored.get("key") == key else None

    def put(self, frame_id: str, key: str, entry: dict) -> None:
        self.folder.mkdir(parents=True, exist_ok=True)
        atomic_write_text(self.folder / f"{frame_id}.json", json.dumps({"key": key, "entry": entry}))

    def keep_only(self, frame_ids) -> None:
        """Forget the frames the page no longer shows (a shorter video, another sampling)."""
        kept = {f"{f}.json" for f in frame_ids}
        for path in self.folder.glob("*.json") if self.folder.is_dir() else ():
            if path.name not in kept:
                path.unlink(missing_ok=True)

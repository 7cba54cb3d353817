"""Reading the pipeline's own artifacts (.npz arrays, JSON documents) with one clear error that
names the file and the rule that remakes it, whether the file is missing, truncated or malformed."""

from __future__ import annotations

import contextlib
import json
import zipfile
from pathlib import Path
from typing import Iterator

import numpy as np

from labelprop.errors import InputError


def _present(path: str | Path, what: str, rule: str) -> Path:
    path = Path(path)
    if not path.is_file():
        raise InputError(path, f"{what} is missing: run the {rule} rule first")
    return path


@contextlib.contextmanager
def open_artifact(path: str | Path, what: str, rule: str) -> Iterator[np.lib.npyio.NpzFile]:
    """np.load(path) for the block; errors inside it (a missing array, a bad shape) come out as
    InputError too, so a reader only states what it expects."""
    path = _present(path, what, rule)
    try:
        with np.load(path, allow_pickle=False) as data:
            yield data
    except InputError:
        raise
    except (OSError, ValueError, KeyError, TypeError, zipfile.BadZipFile) as exc:
        raise InputError(path, f"unreadable {what} ({exc}); delete it and re-run the {rule} rule") from exc


def read_json(path: str | Path, what: str, rule: str):
    """The parsed JSON document at `path`; a missing, unreadable or malformed file is one
    InputError that names the file and the rule that remakes it."""
    path = _present(path, what, rule)
    try:
        return json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise InputError(path, f"unreadable {what} ({exc}); delete it and re-run the {rule} rule") from exc

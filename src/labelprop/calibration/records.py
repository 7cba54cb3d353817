"""The holdout rule's per-sequence file: each method's counts on its held-out propagation keyframes.

    {"sequence": name, "methods": {method: {"variant": v, "keyframes": [ids], "counts": [[wrong, right], ...256]}}}
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from labelprop.calibration.counts import LEVELS
from labelprop.errors import InputError
from labelprop.io import atomic_write_text


def write_holdout(path, sequence: str, methods: dict[str, dict]) -> None:
    """methods: method -> {"variant", "keyframes", "counts" ((256, 2) array)}."""
    body = {"sequence": sequence, "methods": {m: {**r, "counts": np.asarray(r["counts"]).tolist()} for m, r in methods.items()}}
    atomic_write_text(path, json.dumps(body, indent=None) + "\n")


def read_holdout(path) -> dict[str, dict]:
    """method -> {"variant", "keyframes", "counts" ((256, 2) int64)}; InputError naming a broken file."""
    path = Path(path)
    try:
        methods = json.loads(path.read_text())["methods"]
        return {m: {**r, "counts": np.asarray(r["counts"], np.int64).reshape(LEVELS, 2)} for m, r in methods.items()}
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise InputError(path, f"not a calibration holdout file ({exc}); rerun the calibration_holdout rule") from exc

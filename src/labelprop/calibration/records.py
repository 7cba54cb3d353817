"""The holdout rule's file: per sequence, each method's counts on its held-out propagation keyframes.

{"sequences": {name: {method: {"variant": v, "keyframes": [ids], "counts": [[wrong, right], ...256]}}}}
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from labelprop.calibration.counts import LEVELS
from labelprop.errors import InputError
from labelprop.io import atomic_write_text


def write_holdout(path, sequences: dict[str, dict[str, dict]]) -> None:
    """sequences: name -> method -> {"variant", "keyframes", "counts" ((256, 2) array)}."""
    body = {
        "sequences": {
            s: {m: {**r, "counts": np.asarray(r["counts"]).tolist()} for m, r in methods.items()}
            for s, methods in sequences.items()
        }
    }
    atomic_write_text(path, json.dumps(body) + "\n")


def read_holdout(path) -> dict[str, dict[str, dict]]:
    """name -> method -> {"variant", "keyframes", "counts" ((256, 2) int64)}; InputError naming a broken file."""
    path = Path(path)
    try:
        sequences = json.loads(path.read_text())["sequences"]
        return {
            s: {m: {**r, "counts": np.asarray(r["counts"], np.int64).reshape(LEVELS, 2)} for m, r in methods.items()}
            for s, methods in sequences.items()
        }
    except (OSError, ValueError, KeyError, TypeError, AttributeError) as exc:
        raise InputError(path, f"not a calibration holdout file ({exc}); rerun the calibration_holdout rule") from exc

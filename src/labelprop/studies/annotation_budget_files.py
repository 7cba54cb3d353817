"""The annotation budget rule's per-sequence file: each budget point's keyframes and per-frame confusions.

{"sequence": name, "strategy": uniform|suggested, "points": [{"budget", "keyframes", "frames", "confusions"}]}
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from labelprop.errors import InputError
from labelprop.io import atomic_write_text


def write_points(path, sequence: str, strategy: str, points: list[dict]) -> None:
    body = {
        "sequence": sequence,
        "strategy": strategy,
        "points": [{**p, "confusions": np.asarray(p["confusions"]).tolist()} for p in points],
    }
    atomic_write_text(path, json.dumps(body) + "\n")


def read_points(path) -> list[dict]:
    """The points with confusions as (frames, C, C) int64 arrays; InputError naming a broken file."""
    path = Path(path)
    try:
        points = json.loads(path.read_text())["points"]
        return [{**p, "confusions": np.asarray(p["confusions"], np.int64)} for p in points]
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise InputError(
            path, f"not an annotation budget file ({exc}); rerun the annotation_budget_points rule"
        ) from exc

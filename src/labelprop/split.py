"""Split a sequence's annotated keyframes into a propagation set and an evaluation set.

Rule (paper 1, Table I): ceil(ratio * KF-all) keyframes propagate, the rest evaluate
(this reproduces every row of Table I with ratio 0.75). Evaluation keyframes are drawn at
random, seeded by (split seed, sequence name), from the interior keyframes only, so each one
lies between two propagation keyframes exactly as the unlabelled frames do; the first and
last keyframes always propagate (unless there are too few keyframes for that).

A store's `evaluation_only` frames (annotated off the keyframe grid) are not split: they always
evaluate, whatever the ratio, and are listed again under `evaluation_only`.
"""

from __future__ import annotations

import json
import math
import zlib

import numpy as np

from labelprop.errors import InputError
from labelprop.io.artifacts import read_json
from labelprop.io.atomic import atomic_write_text


def propagation_count(n_keyframes: int, ratio: float) -> int:
    return min(n_keyframes, max(1, math.ceil(ratio * n_keyframes - 1e-9)))


def split_keyframes(keyframes: list[str], ratio: float, seed: int, sequence: str, evaluation_only=()) -> dict:
    held_out = set(evaluation_only)
    annotated = keyframes
    keyframes = [k for k in keyframes if k not in held_out]
    if not keyframes:
        raise ValueError(f"sequence {sequence} has no annotated keyframes to split")
    n_eval = len(keyframes) - propagation_count(len(keyframes), ratio)
    interior = list(range(1, len(keyframes) - 1))
    pool = interior if len(interior) >= n_eval else list(range(len(keyframes)))
    rng = np.random.default_rng([seed, zlib.crc32(sequence.encode())])
    chosen = set(rng.choice(pool, size=n_eval, replace=False).tolist()) if n_eval else set()
    return {
        "sequence": sequence,
        "ratio": ratio,
        "seed": seed,
        "propagate": [k for i, k in enumerate(keyframes) if i not in chosen],
        "evaluate": [k for k in annotated if k in held_out or (k in keyframes and keyframes.index(k) in chosen)],
        "evaluation_only": [k for k in annotated if k in held_out],
    }


def write_split(path, split: dict) -> None:
    atomic_write_text(path, json.dumps(split, indent=1) + "\n")


def read_split(path) -> dict:
    """A split file written by `write_split`; InputError naming the file when it is not one."""
    split = read_json(path, "keyframe split", "split")
    missing = [k for k in ("propagate", "evaluate") if k not in split]
    if missing:
        raise InputError(path, f"keyframe split lacks {missing}; rerun the split rule")
    return split

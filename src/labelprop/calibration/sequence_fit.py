"""Confidence calibrated for one video from its own keyframes, as a user's review page shows it.

The built-in scenes' calibration table fits on their propagation keyframes and measures on the
evaluation frames. A user's own video has no evaluation frames: every annotation propagates. So
its keyframes serve both, leave one out: each held-out keyframe (the interior ones where there
are two, else every one) is propagated from the others (labelprop.calibration.holdout); the map
shown is fitted on all of them, and its error is measured on each keyframe with the map fitted
on the others, so the stated error is that of a map that never saw the pixels it is scored on.
With fewer than two held-out keyframes nothing is fitted: the page shows the raw confidence and
says so.

File (one per sequence and method):
    {"method", "variant", "keyframes": [held out], "pixels", "accuracy", "ece_raw",
     "ece_calibrated" (leave one keyframe out; null when not fitted), "map": [256 floats]}
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from labelprop.calibration.counts import LEVELS
from labelprop.calibration.ece import RAW, expected_calibration_error, pooled_calibration_error
from labelprop.errors import InputError
from labelprop.io import atomic_write_text


@dataclass(frozen=True)
class SequenceCalibration:
    method: str
    variant: str
    keyframes: list[str]
    pixels: int
    accuracy: float | None
    ece_raw: float | None
    ece_calibrated: float | None  # leave one keyframe out; None where nothing was fitted
    map: list[float]  # calibrated confidence of each uint8 level

    @property
    def fitted(self) -> bool:
        return self.ece_calibrated is not None

    def apply(self, confidence: np.ndarray) -> np.ndarray:
        """Calibrated confidence of a [0, 1] map as PropagatedLabels reads it."""
        level = np.clip(np.round(np.asarray(confidence) * (LEVELS - 1)), 0, LEVELS - 1).astype(np.int64)
        return np.asarray(self.map, np.float32)[level]


def finite_or_none(value: float) -> float | None:
    return None if value is None or not math.isfinite(value) else round(float(value), 6)


def fit_sequence(per_keyframe: dict[str, np.ndarray], method: str, variant: str) -> SequenceCalibration:
    """The calibration of one sequence from its held-out keyframes' counts (keyframe -> (256, 2))."""
    # here: the review page reads this module's file, and importing SciPy would slow every command
    from labelprop.calibration.fit import fit_isotonic
    from labelprop.calibration.holdout import summed_counts

    keyframes = list(per_keyframe)
    total = summed_counts(per_keyframe)
    pixels = int(total.sum())
    accuracy = total[:, 1].sum() / pixels if pixels else float("nan")
    fitted = len(keyframes) >= 2 and pixels > 0
    folds = []
    if fitted:
        for frame_id in keyframes:
            others = total - per_keyframe[frame_id]
            folds.append((per_keyframe[frame_id], fit_isotonic(others)))
    return SequenceCalibration(
        method=method,
        variant=variant,
        keyframes=keyframes,
        pixels=pixels,
        accuracy=finite_or_none(accuracy),
        ece_raw=finite_or_none(expected_calibration_error(total)),
        ece_calibrated=finite_or_none(pooled_calibration_error(folds)) if fitted else None,
        map=[round(float(v), 6) for v in (fit_isotonic(total) if fitted else RAW)],
    )


def write_sequence_calibration(path, calibration: SequenceCalibration) -> None:
    atomic_write_text(path, json.dumps(asdict(calibration), indent=1) + "\n")


def read_sequence_calibration(path) -> SequenceCalibration:
    """The file `write_sequence_calibration` wrote; InputError naming it when it is not one."""
    path = Path(path)
    try:
        calibration = SequenceCalibration(**json.loads(path.read_text()))
        values = np.asarray(calibration.map, np.float64)
        if values.shape != (LEVELS,) or not np.all((values >= 0) & (values <= 1)):
            raise ValueError(f"its map must hold {LEVELS} values in [0, 1]")
    except (OSError, ValueError, TypeError) as exc:
        raise InputError(path, f"not a sequence calibration file ({exc}); rerun the sequence_calibration rule") from exc
    return calibration

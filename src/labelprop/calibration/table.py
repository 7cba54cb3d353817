"""tables/confidence_calibration.*: ECE per method before and after the fitted map, and the maps."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from labelprop.calibration.counts import LEVELS
from labelprop.calibration.ece import RAW, expected_calibration_error
from labelprop.calibration.fit import fit_isotonic


@dataclass
class MethodCounts:
    """One method's counts pooled over the sequences: held-out keyframes (fit) and evaluation frames."""

    method: str
    variant: str
    fit: np.ndarray
    fit_frames: int
    evaluation: np.ndarray
    evaluation_frames: int

    def calibration(self) -> np.ndarray:
        return fit_isotonic(self.fit)


def _mean(counts: np.ndarray, values: np.ndarray) -> float:
    pixels = counts.sum(axis=1)
    return float(np.sum(pixels * values) / pixels.sum()) if pixels.sum() else float("nan")


def method_row(counts: MethodCounts) -> dict:
    """ECE and mean confidence (in %) of the evaluation frames, raw and calibrated."""
    mapped = counts.calibration()
    ev = counts.evaluation
    pixels = int(ev.sum())
    return {
        "method": counts.method,
        "variant": counts.variant,
        "fit_keyframes": counts.fit_frames,
        "fit_pixels": int(counts.fit.sum()),
        "evaluation_frames": counts.evaluation_frames,
        "evaluation_pixels": pixels,
        "accuracy": 100 * ev[:, 1].sum() / pixels if pixels else float("nan"),
        "confidence_before": 100 * _mean(ev, RAW),
        "confidence_after": 100 * _mean(ev, mapped),
        "ece_before": 100 * expected_calibration_error(ev, RAW),
        "ece_after": 100 * expected_calibration_error(ev, mapped),
        "fit_ece_before": 100 * expected_calibration_error(counts.fit, RAW),
    }


def calibration_table(methods: list[MethodCounts]) -> pd.DataFrame:
    return pd.DataFrame([method_row(m) for m in methods])


def maps_table(methods: list[MethodCounts]) -> pd.DataFrame:
    """Each confidence level 0..255 (as stored in confidence/<id>.png) -> each method's calibrated
    probability of being right, for applying the calibration to any output of that method."""
    return pd.DataFrame({"level": np.arange(LEVELS), "raw": RAW, **{m.method: m.calibration() for m in methods}})

"""A monotone map from raw confidence to the probability of being right, fitted to held-out counts.

Isotonic regression (SciPy's pool-adjacent-violators, `scipy.optimize.isotonic_regression`) keeps
the order of the confidence values (a more confident pixel never ends up less confident) and
assumes no shape beyond that; with the counts as weights it is fitted on the 256 confidence levels
in microseconds. (scikit-learn's IsotonicRegression fits the same: importing it takes a second of
every calibration job, a third of a `labelprop run` calibration's time.)
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import isotonic_regression

from labelprop.calibration.ece import RAW


def fit_isotonic(counts: np.ndarray) -> np.ndarray:
    """The calibrated confidence of each of the 256 levels (a lookup table); levels the fit data
    lack are interpolated between their fitted neighbours (beyond the ends: the end's value).
    Without any fit data: the raw confidence."""
    counts = np.asarray(counts, np.float64)
    pixels = counts.sum(axis=1)
    seen = pixels > 0
    if not seen.any():
        return RAW.copy()
    fitted = isotonic_regression(counts[seen, 1] / pixels[seen], weights=pixels[seen], increasing=True).x
    return np.interp(RAW, RAW[seen], np.clip(fitted, 0.0, 1.0))

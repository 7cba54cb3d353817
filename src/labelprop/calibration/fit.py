"""A monotone map from raw confidence to the probability of being right, fitted to held-out counts.

Isotonic regression (scikit-learn) keeps the order of the confidence values (a more confident
pixel never ends up less confident) and assumes no shape beyond that; with the counts as sample
weights it is fitted once per method on a few million pixels in milliseconds.
"""

from __future__ import annotations

import numpy as np
from sklearn.isotonic import IsotonicRegression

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
    model = IsotonicRegression(y_min=0.0, y_max=1.0, increasing=True, out_of_bounds="clip")
    model.fit(RAW[seen], counts[seen, 1] / pixels[seen], sample_weight=pixels[seen])
    return model.predict(RAW)

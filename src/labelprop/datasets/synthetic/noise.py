"""Fast Gaussian samples for per-pixel sensor noise.

numpy's Gaussian sampler costs more than the rest of a frame's noise model, so samples are
drawn as uniform 16-bit integers and looked up in a table of the normal quantiles at the
65536 bin centres: a Gaussian quantised to 1/65536 in probability and cut at about 4.3
standard deviations, which is plenty for image noise.
"""

from __future__ import annotations

import numpy as np
from scipy.special import ndtri

_STANDARD_QUANTILES = ndtri((np.arange(2**16) + 0.5) / 2**16)


class Gaussian:
    """Samples of N(mean, std^2) as float32."""

    def __init__(self, mean: float = 0.0, std: float = 1.0) -> None:
        self.quantiles = (mean + std * _STANDARD_QUANTILES).astype(np.float32)

    def sample(self, rng: np.random.Generator, size: int) -> np.ndarray:
        # uint16 draws always index the table: clip mode skips numpy's bounds check
        return np.take(self.quantiles, rng.integers(0, 2**16, size, dtype=np.uint16), mode="clip")


STANDARD_NORMAL = Gaussian()

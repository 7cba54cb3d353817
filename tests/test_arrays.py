"""The shared array helpers give numpy's answers."""

import numpy as np

from labelprop.arrays import distinct


def test_distinct_equals_numpy_unique():
    rng = np.random.default_rng(0)
    for values in (
        rng.integers(0, 50, 1000),
        rng.integers(-(10**12), 10**12, 500),
        np.array([], dtype=np.int64),
        np.array([[3, 1], [3, 2]]),
    ):
        assert np.array_equal(distinct(values), np.unique(values))
        assert distinct(values).dtype == np.unique(values).dtype

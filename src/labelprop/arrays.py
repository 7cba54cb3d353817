"""Array helpers the hot loops share.

`np.unique` of a 1-D integer array goes through a hash table in numpy 2.4, which is 20-30x
slower than sorting for the few hundred thousand keys a frame produces; `distinct` sorts.
"""

from __future__ import annotations

import numpy as np


def distinct(values: np.ndarray) -> np.ndarray:
    """Sorted distinct values of an array (flattened): the same result as np.unique(values)."""
    ordered = np.sort(np.asarray(values).ravel())
    if ordered.size == 0:
        return ordered
    keep = np.empty(ordered.size, dtype=bool)
    keep[0] = True
    np.not_equal(ordered[1:], ordered[:-1], out=keep[1:])
    return ordered[keep]

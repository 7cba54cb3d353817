"""Holm's correction for a table's family of claims.

A table that tests many claims at p < 0.05 finds some by chance; Holm's step-down procedure
(Holm, 1979) keeps the chance of any false "holds" in the family at 5 % without assuming the
tests independent, and rejects everything Bonferroni's correction does, and often more. Tests
of the same models on the same units (Table III's equal budget trains some sets exactly as
paper 1's schedule does) are one hypothesis, so they count once.
"""

from __future__ import annotations

import numpy as np

CORRECTION = "Holm"


def holm(p_values) -> np.ndarray:
    """Holm-adjusted p-values, in the input's order: the k-th smallest of m is multiplied by
    m - k + 1, made non-decreasing in that order and capped at 1, so a claim holds after the
    correction exactly when its adjusted p is below the family's level. A NaN (a claim that
    could not be tested) stays NaN but still counts in m, as a p of 1 would: the family is what
    the table declared, not what the data happened to allow."""
    p = np.asarray(p_values, dtype=np.float64)
    adjusted = np.full(p.shape, np.nan)
    tested = np.flatnonzero(np.isfinite(p))
    order = tested[np.argsort(p[tested], kind="stable")]
    steps = p[order] * (len(p) - np.arange(len(order)))
    adjusted[order] = np.minimum(1.0, np.maximum.accumulate(steps)) if len(order) else steps
    return adjusted


def holm_by_hypothesis(p_values, hypotheses) -> tuple[np.ndarray, int]:
    """(adjusted p per test, m): tests with the same hypothesis key (the same models compared on
    the same metric) are one hypothesis of the family and share its adjusted p; m counts the
    distinct hypotheses."""
    p = np.asarray(p_values, dtype=np.float64)
    keys = list(hypotheses)
    first = {}
    for index, key in enumerate(keys):
        first.setdefault(key, index)
    distinct = list(first.values())
    adjusted = dict(zip(first, holm(p[distinct])))
    return np.array([adjusted[key] for key in keys], dtype=np.float64), len(distinct)

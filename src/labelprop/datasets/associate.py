"""Pairing of two time-stamped streams (colour/depth, frames/poses) by nearest timestamp.

RGB-D sensors record colour and depth on separate clocks; every dataset pairs them by the
nearest timestamp, within a tolerance. Unpaired frames of the primary stream are dropped,
but when too many are (a count mismatch, a wrong folder) the reader stops with an error.
"""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np

from labelprop.errors import InputError

log = logging.getLogger("labelprop")


def first_repeat(stamps) -> tuple[int, int] | None:
    """(first index, repeating index) of the first timestamp that occurs twice, else None.

    Streams are paired by time, so two frames of one stream at the same time would both claim
    the same partner (or pose): the readers refuse them rather than guess which is meant."""
    seen = {}
    for index, stamp in enumerate(np.asarray(stamps, dtype=float).tolist()):
        if stamp in seen:
            return seen[stamp], index
        seen[stamp] = index
    return None


def nearest(primary: np.ndarray, secondary: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For each primary timestamp, the index of the nearest secondary one and the |difference|."""
    primary = np.asarray(primary, dtype=float)
    secondary = np.asarray(secondary, dtype=float)
    if secondary.size == 0:
        return np.zeros(primary.shape, dtype=np.int64), np.full(primary.shape, np.inf)
    order = np.argsort(secondary, kind="stable")
    sorted_secondary = secondary[order]
    right = np.clip(np.searchsorted(sorted_secondary, primary), 0, len(sorted_secondary) - 1)
    left = np.clip(right - 1, 0, len(sorted_secondary) - 1)
    pick_left = np.abs(primary - sorted_secondary[left]) <= np.abs(primary - sorted_secondary[right])
    best = np.where(pick_left, left, right)
    return order[best], np.abs(primary - sorted_secondary[best])


def one_to_one(primary: np.ndarray, secondary: np.ndarray, tolerance: float) -> list[tuple[int, int]]:
    """Greedy one-to-one matching, closest pairs first (the rule of TUM's associate.py)."""
    primary = np.asarray(primary, dtype=float)
    secondary = np.asarray(secondary, dtype=float)
    order = np.argsort(secondary, kind="stable")
    sorted_secondary = secondary[order]
    candidates = []
    for i, stamp in enumerate(primary):
        lo = np.searchsorted(sorted_secondary, stamp - tolerance, side="left")
        hi = np.searchsorted(sorted_secondary, stamp + tolerance, side="right")
        for k in range(lo, hi):
            candidates.append((abs(stamp - sorted_secondary[k]), i, int(order[k])))
    candidates.sort()
    used_p, used_s, pairs = set(), set(), []
    for _, i, j in candidates:
        if i not in used_p and j not in used_s:
            used_p.add(i)
            used_s.add(j)
            pairs.append((i, j))
    return sorted(pairs)


def associate(
    primary: np.ndarray,
    secondary: np.ndarray,
    tolerance: float,
    *,
    unique: bool = False,
    max_unpaired: float = 0.05,
    where: str | Path | None = None,
    names: tuple[str, str] = ("colour", "depth"),
) -> list[tuple[int, int]]:
    """Pairs (primary index, secondary index) within `tolerance` seconds, in primary order.

    `unique` forbids reusing a secondary frame. Raises InputError (naming `where`) when more
    than `max_unpaired` of the primary frames find no partner, or when none does.
    """
    primary = np.asarray(primary, dtype=float)
    if primary.size == 0:
        raise InputError(where, f"no {names[0]} frames found (empty sequence)")
    if np.asarray(secondary).size == 0:
        raise InputError(where, f"no {names[1]} frames found for {primary.size} {names[0]} frames")
    if unique:
        pairs = one_to_one(primary, secondary, tolerance)
    else:
        index, diff = nearest(primary, secondary)
        pairs = [(i, int(index[i])) for i in range(primary.size) if diff[i] <= tolerance]
    unpaired = primary.size - len(pairs)
    if not pairs or unpaired > max_unpaired * primary.size:
        raise InputError(
            where,
            f"{unpaired} of {primary.size} {names[0]} frames have no {names[1]} frame within {tolerance} s "
            f"({np.asarray(secondary).size} {names[1]} frames): the streams do not match; check the folder, or raise "
            f"dataset.association_tolerance / dataset.max_unpaired",
        )
    if unpaired:
        log.warning(
            "%s: %d of %d %s frames have no %s frame within %g s and are skipped",
            where,
            unpaired,
            primary.size,
            names[0],
            names[1],
            tolerance,
        )
    return pairs

"""Where a propagation method's remaining errors come from, pixel by pixel (Table II's notes).

Every wrong labelled pixel of a scored frame gets the first cause that applies:

    unseen               no keyframe projects a label within `unseen_px` of it: nothing to propagate
    superpixel boundary  the superpixel oracle is wrong there too: no superpixel-constant labelling is right
    pose / projection    the keyframes' own votes at that pixel name a wrong class (pose, depth or
                         registration error moved the label)
    CRF                  the votes were right or absent nearby and the oracle right: the decode chose wrong
"""

from __future__ import annotations

import cv2
import numpy as np
import pandas as pd

from labelprop.propagation.keyframes import scored_frames

CAUSES = ("unseen", "superpixel boundary", "pose / projection", "CRF")


UNSEEN_PX = 8  # a pixel this far from every projected label counts as unseen


def error_causes(
    truth: np.ndarray, predicted: np.ndarray, votes: np.ndarray, oracle: np.ndarray, unseen_px: int = UNSEEN_PX
) -> dict:
    """Counts of labelled pixels, of wrong ones and of each cause in one frame.
    votes: projection_votes' labels (0 = no vote); oracle: the superpixel oracle's labels."""
    labelled = truth > 0
    wrong = labelled & (predicted != truth)
    voted = (votes > 0).astype(np.uint8)
    if unseen_px > 0:
        voted = cv2.dilate(voted, np.ones((2 * unseen_px + 1, 2 * unseen_px + 1), np.uint8))
    unseen = wrong & (voted == 0)
    boundary = wrong & ~unseen & (oracle != truth)
    projection = wrong & ~unseen & ~boundary & (votes > 0) & (votes != truth)
    crf = wrong & ~unseen & ~boundary & ~projection
    counts = [int(m.sum()) for m in (unseen, boundary, projection, crf)]
    return {"labelled": int(labelled.sum()), "wrong": int(wrong.sum()), **dict(zip(CAUSES, counts))}


def sequence_error_rows(stores: dict, splits: dict, runs: dict, methods, score_every: int) -> list[dict]:
    """`error_causes` of every dense-protocol frame, for each of `methods` whose run, and the
    projection_votes and superpixel_oracle runs of the same sequence, are in `runs`
    ((method, sequence) -> PropagatedLabels). Stores without dense ground truth give no rows."""
    rows = []
    for method in methods:
        for sequence, store in stores.items():
            needed = [runs.get((m, sequence)) for m in (method, "projection_votes", "superpixel_oracle")]
            if None in needed or not store.meta.has_gt:
                continue
            ours, votes, oracle = needed
            split = splits[sequence]
            for frame_id in scored_frames(store.frame_ids, split["propagate"], split["evaluate"], score_every):
                causes = error_causes(
                    store.gt(frame_id), ours.labels(frame_id), votes.labels(frame_id), oracle.labels(frame_id)
                )
                rows.append({"method": method, "sequence": sequence, **causes})
    return rows


def error_table(rows: list[dict]) -> pd.DataFrame:
    """rows: {method, sequence, labelled, wrong, <cause>...} summed per frame. Per method and
    sequence (and `all`): error and each cause in percent of the labelled pixels (no rows: an
    empty table with the same columns)."""
    columns = ["labelled", "wrong", *CAUSES]
    names = {"wrong": "error", **{c: f"{c} (%)" for c in CAUSES}}
    if not rows:
        return pd.DataFrame(columns=["method", "sequence", *[names.get(c, c) for c in columns]])
    frame = pd.DataFrame(rows)
    per_sequence = frame.groupby(["method", "sequence"], sort=False)[columns].sum().reset_index()
    total = frame.groupby("method", sort=False)[columns].sum().reset_index()
    total.insert(1, "sequence", "all")
    out = []
    for method in frame["method"].unique():
        out += [per_sequence[per_sequence.method == method], total[total.method == method]]
    table = pd.concat(out, ignore_index=True)
    for column in ["wrong", *CAUSES]:
        table[column] = 100.0 * table[column] / table["labelled"].clip(lower=1)
    return table.rename(columns=names)

"""Where a propagation method's remaining errors come from, pixel by pixel (Table II's notes).

Every wrong labelled pixel of a scored frame gets the first cause that applies:

    unseen               neither of the frame's two nearest keyframes projects a label within
                         `unseen_px` of it: nothing for paper 1's propagation to carry there
                         (projection_every_keyframe's gain over ours is mostly here)
    superpixel boundary  the superpixel oracle is wrong there too: no superpixel-constant labelling is right
    pose / projection    the keyframes' own votes at that pixel name a wrong class (pose, depth or
                         registration error moved the label)
    CRF                  the votes were right or absent nearby and the oracle right: the decode chose wrong
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from labelprop.config.propagation import EvidenceConfig
from labelprop.evaluation.table2 import protocol_frames
from labelprop.propagation.evidence_mask import within_reach

CAUSES = ("unseen", "superpixel boundary", "pose / projection", "CRF")


# a pixel this far from every projected label counts as unseen: the evidence mask's default reach
UNSEEN_PX = EvidenceConfig().reach_px


def error_causes(
    truth: np.ndarray, predicted: np.ndarray, votes: np.ndarray, oracle: np.ndarray, unseen_px: int = UNSEEN_PX
) -> dict:
    """Counts of labelled pixels, of wrong ones and of each cause in one frame.
    votes: projection_votes' labels (0 = no vote); oracle: the superpixel oracle's labels."""
    labelled = truth > 0
    wrong = labelled & (predicted != truth)
    unseen = wrong & ~within_reach(votes > 0, unseen_px)
    boundary = wrong & ~unseen & (oracle != truth)
    projection = wrong & ~unseen & ~boundary & (votes > 0) & (votes != truth)
    crf = wrong & ~unseen & ~boundary & ~projection
    counts = [int(m.sum()) for m in (unseen, boundary, projection, crf)]
    return {"labelled": int(labelled.sum()), "wrong": int(wrong.sum()), **dict(zip(CAUSES, counts))}


def breakdown_protocol(stores: dict) -> str:
    """The protocol whose frames the breakdown reads: `dense` where every store has dense ground
    truth, else `keyframes` (evaluation frames against their annotations), so data annotated on
    keyframes only still gets one, on the frames its Table II scores."""
    return "dense" if all(store.meta.has_gt for store in stores.values()) else "keyframes"


def sequence_error_rows(stores: dict, splits: dict, runs: dict, methods, score_every: int, protocol="dense") -> list:
    """`error_causes` of every frame `protocol` scores (`dense`: against the dense ground truth,
    `keyframes`: the evaluation frames against their annotations), for each of `methods` whose
    run, and the projection_votes and superpixel_oracle runs of the same sequence, are in `runs`
    ((method, sequence) -> PropagatedLabels). Under `dense`, stores without it give no rows.
    Rows run method by method, then sequence by sequence, then frame by frame; a frame's truth,
    votes and oracle labels are read once for all methods."""
    methods = list(methods)
    rows_of = [[] for _ in methods]  # per method (in the order given), its rows
    for sequence, store in stores.items():
        if protocol == "dense" and not store.meta.has_gt:
            continue
        votes, oracle = runs.get(("projection_votes", sequence)), runs.get(("superpixel_oracle", sequence))
        scored = [(i, method, runs.get((method, sequence))) for i, method in enumerate(methods)]
        scored = [(i, method, ours) for i, method, ours in scored if ours is not None]
        if votes is None or oracle is None or not scored:
            continue
        frames, truth_of = protocol_frames(store, splits[sequence], protocol, score_every)
        for frame_id in frames:
            read = None  # (truth, votes, oracle) of this frame, read for the first method
            for i, method, ours in scored:
                if read is None:  # in the order error_causes takes them, this method's labels second
                    truth, predicted = truth_of(frame_id), ours.labels(frame_id)
                    read = truth, votes.labels(frame_id), oracle.labels(frame_id)
                else:
                    predicted = ours.labels(frame_id)
                causes = error_causes(read[0], predicted, read[1], read[2])
                rows_of[i].append({"method": method, "sequence": sequence, **causes})
    return [row for rows in rows_of for row in rows]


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

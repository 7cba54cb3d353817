"""Paper 1, Table III: SegNet trained on each training set, scored on the test keyframes,
ours beside the paper's (global, average per-class and mean IoU accuracy, %)."""

from __future__ import annotations

import pandas as pd

from labelprop.nets.trainsets import TRAINSETS
from labelprop.paper_numbers import PAPER1_TABLE3, PAPER1_TABLE3_SIZES


def segnet_table(rows: list[dict]) -> pd.DataFrame:
    """rows: dicts with trainset (slug), images, gt_images, prop_images, iterations, and the
    scores global, per_class, iou as fractions in [0, 1]."""
    records = []
    for row in rows:
        name = TRAINSETS[row["trainset"]]
        paper = PAPER1_TABLE3.get(name, (None,) * 3)
        records.append({
            "train_set": name,
            "images": row["images"],
            "gt_images": row["gt_images"],
            "prop_images": row["prop_images"],
            "iterations": row["iterations"],
            "global": 100 * row["global"],
            "per_class": 100 * row["per_class"],
            "iou": 100 * row["iou"],
            "paper_images": PAPER1_TABLE3_SIZES.get(name),
            "paper_global": paper[0],
            "paper_per_class": paper[1],
            "paper_iou": paper[2],
        })
    table = pd.DataFrame.from_records(records)
    for column in ("images", "gt_images", "prop_images", "iterations", "paper_images"):
        table[column] = table[column].astype("Int64")
    return table


def gain_over_gt(table: pd.DataFrame, name: str = "GT+Prop-large") -> dict:
    """Points gained by `name` over GT, ours and the paper's, for the notes under the table."""
    ours = table.set_index("train_set")
    out = {}
    for metric in ("global", "per_class", "iou"):
        out[metric] = float(ours.loc[name, metric] - ours.loc["GT", metric])
        out[f"paper_{metric}"] = float(ours.loc[name, f"paper_{metric}"] - ours.loc["GT", f"paper_{metric}"])
    return out

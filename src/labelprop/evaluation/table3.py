"""Paper 1, Table III: SegNet trained on each training set, scored on the test keyframes,
ours beside the paper's (global, average per-class and mean IoU accuracy, %).

A short training run from scratch ends wherever its seed leads it, so every training set is
trained with each of `segnet.seeds`: the table gives the mean over seeds and the sample
standard deviation (`*_std`, empty with one seed), and the gain of GT+Prop-large over GT is
also compared seed by seed (same initial weights and batch order for both sets).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from labelprop.nets.trainsets import TRAINSETS
from labelprop.paper_numbers import PAPER1_TABLE3, PAPER1_TABLE3_SIZES

METRICS = ("global", "per_class", "iou")


def _spread(values: list[float]) -> float:
    return float(np.std(values, ddof=1)) if len(values) > 1 else float("nan")


def segnet_table(rows: list[dict]) -> pd.DataFrame:
    """rows: one per training set, dicts with trainset (slug), images, gt_images, prop_images,
    iterations and `runs`, a list of {seed, global, per_class, iou} with scores in [0, 1]."""
    records = []
    for row in rows:
        name = TRAINSETS[row["trainset"]]
        paper = PAPER1_TABLE3.get(name, (None,) * 3)
        record = {"train_set": name, "images": row["images"], "gt_images": row["gt_images"],
                  "prop_images": row["prop_images"], "iterations": row["iterations"], "seeds": len(row["runs"])}
        for metric in METRICS:
            values = [100 * run[metric] for run in row["runs"]]
            record[metric] = float(np.mean(values))
            record[f"{metric}_std"] = _spread(values)
        record.update({"paper_images": PAPER1_TABLE3_SIZES.get(name), "paper_global": paper[0],
                       "paper_per_class": paper[1], "paper_iou": paper[2]})
        records.append(record)
    table = pd.DataFrame.from_records(records)
    for column in ("images", "gt_images", "prop_images", "iterations", "seeds", "paper_images"):
        table[column] = table[column].astype("Int64")
    return table


def runs_table(rows: list[dict]) -> pd.DataFrame:
    """Every (training set, seed) run's scores in %, the long form behind Table III."""
    return pd.DataFrame.from_records([
        {"train_set": TRAINSETS[row["trainset"]], "seed": run["seed"], **{m: 100 * run[m] for m in METRICS}}
        for row in rows for run in row["runs"]
    ])


def gain_over_gt(table: pd.DataFrame, runs: pd.DataFrame | None = None, name: str = "GT+Prop-large") -> dict:
    """Points gained by `name` over GT (means over seeds), the paper's, and with `runs` for
    every metric the seed-by-seed gains (`paired_<metric>`) and how many seeds `name` wins
    (`wins_<metric>`)."""
    ours = table.set_index("train_set")
    out = {}
    for metric in METRICS:
        out[metric] = float(ours.loc[name, metric] - ours.loc["GT", metric])
        out[f"paper_{metric}"] = float(ours.loc[name, f"paper_{metric}"] - ours.loc["GT", f"paper_{metric}"])
        if runs is not None:
            by_seed = runs.pivot(index="seed", columns="train_set", values=metric)
            paired = (by_seed[name] - by_seed["GT"]).dropna()
            out[f"paired_{metric}"] = [float(v) for v in paired]
            out[f"wins_{metric}"] = int((paired > 0).sum())
    return out

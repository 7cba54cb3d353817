"""Paper 2, Table 3: accuracy of the semantic map's voxel labels per scene, majority vote
(baseline) against the dense CRF (ours), with an average row and paper 2's numbers.

Beside them, when the maps' metrics carry them: a floor (every voxel labelled with the class most
frequent among the other scenes' voxels) and a ceiling, an ORACLE that reads the ground truth
(the consistent segments, each given its true majority class, fused by majority vote); the
average row carries the 95 % t-interval of each mean over the scenes, and `claim` tests paper
2's claim that ours beats the baseline, scene against scene: the table's family is that one
test (Holm's correction leaves it as it is), with the smallest gain the scenes could detect
beside paper 2's own.

No timings: two runs of the same config give byte-identical tables, so the dense CRF's time
stays in the mapping_map log, metrics.json and the rule's benchmark file."""

from __future__ import annotations

import numpy as np
import pandas as pd

from labelprop.evaluation.family import family_columns, gain_text
from labelprop.evaluation.mapping_ablation import floor_accuracies
from labelprop.evaluation.multiple_testing import CORRECTION
from labelprop.evaluation.paired import TEST_NAME, claim_verdict, mean_interval, paired_t
from labelprop.paper_numbers import PAPER2_TABLE3, PAPER2_TABLE3_AVERAGE

INTERVALS = ("floor", "baseline", "ours", "gain", "ceiling_oracle")


def table3(rows: list[dict]) -> pd.DataFrame:
    """rows: {scene, paper_scene, baseline, ours, voxels} with accuracies in [0, 1], and where
    every row has them, `oracle` (an accuracy) and `truth_counts` (voxels per true class), which
    add the floor, the ORACLE ceiling and the average row's intervals. Other keys, such as
    metrics.json's crf_seconds, are left out of the table."""
    bounded = bool(rows) and all("oracle" in r and "truth_counts" in r for r in rows)
    floors = floor_accuracies({r["scene"]: np.asarray(r["truth_counts"]) for r in rows}) if bounded else {}
    records = []
    for row in rows:
        paper = PAPER2_TABLE3.get(row["paper_scene"], (None, None))
        records.append(
            {
                "scene": row["scene"],
                **({"floor": floors[row["scene"]]} if bounded else {}),
                "baseline": 100 * row["baseline"],
                "ours": 100 * row["ours"],
                "gain": 100 * (row["ours"] - row["baseline"]),
                **({"ceiling_oracle": 100 * row["oracle"]} if bounded else {}),
                "voxels": int(row["voxels"]),
                "paper_baseline": paper[0],
                "paper_ours": paper[1],
            }
        )
    if records:
        keys = [k for k in INTERVALS if k in records[0]]
        average = {"scene": "average"}
        for key in keys:
            mean, low, high = mean_interval([r[key] for r in records])
            average[key] = mean
            if bounded:
                average[f"{key}_ci_low"], average[f"{key}_ci_high"] = low, high
        average.update(
            {
                "voxels": int(round(np.mean([r["voxels"] for r in records]))),
                "paper_baseline": PAPER2_TABLE3_AVERAGE[0],
                "paper_ours": PAPER2_TABLE3_AVERAGE[1],
            }
        )
        records.append(average)
    return pd.DataFrame.from_records(records)


def claim_test(table: pd.DataFrame) -> pd.DataFrame:
    """Paper 2's claim on Table 3, ours against the baseline scene against scene: one row with
    the paired t-test, paper 2's gain and the family's columns (a family of this one test)."""
    scenes = table[table["scene"] != "average"]
    test = paired_t(scenes["ours"].to_numpy(), scenes["baseline"].to_numpy())
    row = {
        "claim": "ours beats the baseline",
        **test,
        "test": TEST_NAME,
        "verdict": claim_verdict(test["mean_gain"], test["p_value"]),
        "paper_gain": PAPER2_TABLE3_AVERAGE[1] - PAPER2_TABLE3_AVERAGE[0],
    }
    return family_columns(pd.DataFrame([row]))


def claim(table: pd.DataFrame) -> str:
    """Paper 2's claim on Table 3, tested scene against scene, as one sentence."""
    test = claim_test(table).iloc[0]
    return (
        f"Paper 2's claim, ours beats the baseline, over {test['n']} scenes ({TEST_NAME}; the table's family is this "
        f"one test): {gain_text(test, unit=' points')}: **{test['reading']}** (after {CORRECTION}'s correction; "
        f"uncorrected: {test['verdict']})."
    )

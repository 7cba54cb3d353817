"""Paper 2, Table 3: accuracy of the semantic map's voxel labels per scene, majority vote
(baseline) against the dense CRF (ours), with an average row and paper 2's numbers.

No timings: two runs of the same config give byte-identical tables, so the dense CRF's time
stays in the mapping_map log, metrics.json and the rule's benchmark file."""

from __future__ import annotations

import numpy as np
import pandas as pd

from labelprop.paper_numbers import PAPER2_TABLE3, PAPER2_TABLE3_AVERAGE


def table3(rows: list[dict]) -> pd.DataFrame:
    """rows: {scene, paper_scene, baseline, ours, voxels} with accuracies in [0, 1] (other keys, such as
    metrics.json's crf_seconds, are left out of the table)."""
    records = []
    for row in rows:
        paper = PAPER2_TABLE3.get(row["paper_scene"], (None, None))
        records.append(
            {
                "scene": row["scene"],
                "baseline": 100 * row["baseline"],
                "ours": 100 * row["ours"],
                "gain": 100 * (row["ours"] - row["baseline"]),
                "voxels": int(row["voxels"]),
                "paper_baseline": paper[0],
                "paper_ours": paper[1],
            }
        )
    if records:
        mean = {key: float(np.mean([r[key] for r in records])) for key in ("baseline", "ours", "gain")}
        records.append(
            {
                "scene": "average",
                **mean,
                "voxels": int(round(np.mean([r["voxels"] for r in records]))),
                "paper_baseline": PAPER2_TABLE3_AVERAGE[0],
                "paper_ours": PAPER2_TABLE3_AVERAGE[1],
            }
        )
    return pd.DataFrame.from_records(records)

"""Paper 1, Table I: frames and keyframes per sequence (ours beside the paper's)."""

from __future__ import annotations

import pandas as pd

from labelprop.paper_numbers import PAPER1_TABLE1


def keyframe_table(rows: list[dict]) -> pd.DataFrame:
    """rows: dicts with sequence, paper_name, role, frames, splits ({propagate, evaluate}).

    kf_* count the keyframe grid as Table I does; extra_eval the annotated frames off the grid
    that only evaluate (the split's evaluation_only).
    """
    records = []
    for row in rows:
        paper = PAPER1_TABLE1.get(row["paper_name"], (None,) * 4)
        extra = set(row["split"].get("evaluation_only", []))
        held_out_grid = [k for k in row["split"]["evaluate"] if k not in extra]
        records.append(
            {
                "sequence": row["sequence"],
                "role": row["role"],
                "frames": row["frames"],
                "kf_all": len(row["split"]["propagate"]) + len(held_out_grid),
                "kf_prop": len(row["split"]["propagate"]),
                "kf_eval": len(held_out_grid),
                "extra_eval": len(extra),
                "paper_sequence": row["paper_name"] if paper[0] is not None else "",
                "paper_frames": paper[0],
                "paper_kf_all": paper[1],
                "paper_kf_prop": paper[2],
                "paper_kf_eval": paper[3],
            }
        )
    table = pd.DataFrame.from_records(records)
    total = {"sequence": "total", "role": ""}
    for column in table.columns[2:]:
        if column != "paper_sequence":
            total[column] = table[column].sum(min_count=1)
    total["paper_sequence"] = ""
    table = pd.concat([table, pd.DataFrame([total])], ignore_index=True)
    for column in (
        "frames",
        "kf_all",
        "kf_prop",
        "kf_eval",
        "extra_eval",
        "paper_frames",
        "paper_kf_all",
        "paper_kf_prop",
        "paper_kf_eval",
    ):
        table[column] = table[column].astype("Int64")
    return table

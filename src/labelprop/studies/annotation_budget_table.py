"""tables/annotation_budget.*: mean accuracy against annotated keyframes per strategy, and how
many keyframes uniform spacing needs for the mean IoU the suggested keyframes reach.

Rows are Table II's mean rows (labelprop.evaluation.table2.propagation_table: the mean over the
sequences, a 95 % t interval over them), one per strategy and budget (keyframes per
sequence). Uniform spacing's need at a suggested point is read off its own curve by linear
interpolation between budgets; outside the budgets measured it is not extrapolated.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from labelprop.evaluation.table2 import propagation_table
from labelprop.studies.sweeps import sweep_summary

GOAL_SAVED = 30.0  # the goal: the same mean IoU with at least 30 % fewer keyframes
PARAMETER = "keyframes"


def budget_records(points: dict[tuple[str, str], list[dict]]) -> list[dict]:
    """propagation_table records from (sequence, strategy) -> budget_points."""
    return [
        {
            "sequence": sequence,
            "method": strategy,
            "variant": f"kf{p['budget']}",
            "protocol": "dense",
            "confusions": p["confusions"],
            "keyframes_used": len(p["keyframes"]),
        }
        for (sequence, strategy), run in points.items()
        for p in run
    ]


def uniform_need(curve: pd.DataFrame, iou: float) -> float:
    """Keyframes uniform spacing needs for `iou`, interpolated on its curve; nan outside it."""
    curve = curve.sort_values(PARAMETER)
    budgets, ious = curve[PARAMETER].to_numpy(float), curve["mean_iou"].to_numpy(float)
    for i in range(len(budgets)):
        if ious[i] >= iou:
            if i == 0:
                return float(budgets[0]) if np.isclose(ious[0], iou) else float("nan")
            return float(budgets[i - 1] + (iou - ious[i - 1]) / (ious[i] - ious[i - 1]) * (budgets[i] - budgets[i - 1]))
    return float("nan")


def budget_table(records: list[dict], class_names) -> pd.DataFrame:
    table = propagation_table(records, class_names)
    values = {(r["method"], r["variant"]): int(r["variant"][2:]) for r in records}
    summary = sweep_summary(table, values, PARAMETER).drop(columns=["protocol"]).rename(columns={"method": "strategy"})
    means = table[table["sequence"] == "mean"].set_index(["method", "variant"])
    summary["mean_iou_ci_low"] = [
        means.loc[(s, v), "mean_iou_ci_low"] for s, v in zip(summary["strategy"], summary["variant"])
    ]
    summary["mean_iou_ci_high"] = [
        means.loc[(s, v), "mean_iou_ci_high"] for s, v in zip(summary["strategy"], summary["variant"])
    ]
    used = pd.DataFrame(records).groupby(["method", "variant"])["keyframes_used"].mean()
    summary["keyframes_used"] = [float(used[(s, v)]) for s, v in zip(summary["strategy"], summary["variant"])]
    uniform = summary[summary["strategy"] == "uniform"]
    need = [
        uniform_need(uniform, iou) if s == "suggested" else np.nan
        for s, iou in zip(summary["strategy"], summary["mean_iou"])
    ]
    summary["uniform_keyframes_same_iou"] = need
    summary["keyframes_saved_percent"] = [
        100 * (1 - u / n) if n == n else np.nan for u, n in zip(summary["keyframes_used"], need)
    ]
    return summary.drop(columns=["variant"])


def reading(summary: pd.DataFrame) -> str:
    """One sentence per suggested budget and the goal's verdict, generated from the table."""
    lines = []
    held = 0
    suggested = summary[summary["strategy"] == "suggested"]
    largest = summary.loc[summary["strategy"] == "uniform", PARAMETER].max()
    for _, row in suggested.iterrows():
        n = row[PARAMETER]
        if row["uniform_keyframes_same_iou"] == row["uniform_keyframes_same_iou"]:
            saved = row["keyframes_saved_percent"]
            held += saved >= GOAL_SAVED
            fewer = f"{saved:.0f} % fewer keyframes" if saved >= 0 else f"{-saved:.0f} % more keyframes"
            lines.append(
                f"- {n} suggested keyframe{'s' * (n != 1)}: mean IoU {row['mean_iou']:.1f} %, which uniform spacing "
                f"reaches with {row['uniform_keyframes_same_iou']:.2f}: {fewer}."
            )
        else:
            lines.append(
                f"- {n} suggested keyframe{'s' * (n != 1)}: mean IoU {row['mean_iou']:.1f} %, "
                "outside uniform spacing's curve "
                f"({summary.loc[summary['strategy'] == 'uniform', 'mean_iou'].min():.1f}-"
                f"{summary.loc[summary['strategy'] == 'uniform', 'mean_iou'].max():.1f} % "
                f"for up to {largest} keyframes): not compared."
            )
    compared = int(suggested["uniform_keyframes_same_iou"].notna().sum())
    verdict = (
        "holds" if compared and held == compared else "does not hold" if held == 0 and compared else "holds in part"
    )
    lines.append(
        f"Goal (the same mean IoU with at least {GOAL_SAVED:.0f} % fewer keyframes): {verdict} at {held} of {compared} "
        f"compared budgets (no interval is put on the saving)."
    )
    return "\n".join(lines)

"""The frames paper 2 maps per scene: how many of the video's frames, how far apart, and how well
its own world frame (first camera at the origin, gravity and floor from the data) matches the
truth, where the truth is known."""

from __future__ import annotations

import numpy as np
import pandas as pd

COLUMNS = ("frames", "mapped", "mean_translation_m", "mean_rotation_deg", "up_error_deg", "height_error_cm")


def frames_table(reports: list[dict]) -> pd.DataFrame:
    """reports: mapping_frames' JSON per scene -> one row per scene and a mean row."""
    records = []
    for r in reports:
        height = r.get("height_error_m")
        records.append(
            {
                "scene": r["sequence"],
                "selection": r["selection"],
                "gravity": r["gravity"],
                "frames": r["frames"],
                "mapped": r["mapped"],
                "mean_translation_m": r["mean_translation_m"],
                "mean_rotation_deg": r["mean_rotation_deg"],
                "up_error_deg": np.nan if r.get("up_error_deg") is None else r["up_error_deg"],
                "height_error_cm": np.nan if height is None else 100.0 * height,
            }
        )
    if records:
        mean = {
            c: float(np.nanmean([rec[c] for rec in records]))
            if not all(np.isnan(rec[c]) for rec in records)
            else np.nan
            for c in COLUMNS
        }
        records.append(
            {"scene": "mean", "selection": records[0]["selection"], "gravity": records[0]["gravity"], **mean}
        )
    return pd.DataFrame.from_records(records)

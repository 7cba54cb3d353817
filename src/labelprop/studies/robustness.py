"""Robustness curves of the propagation: which runs each axis needs, and the summary table.

Projection propagation (paper 1, III-B) trusts the camera poses, the registration of depth to
colour and the keyframes being close in time; each axis degrades one of them by a known amount
and reads Table II's accuracy against it (docs/robustness.md):

    pose translation   every pose moved t cm        (labelprop.propagation.perturb.perturb_poses)
    pose rotation      every pose turned r degrees
    misregistration    every depth map shifted px pixels to the right of colour
    keyframe spacing   the keyframe split of another ratio; x = its mean seconds between keyframes

Every point is a propagation variant (labelprop.propagation.variant), cached on its own as sweep
points are; the zero point of the pose and misregistration axes, and split.ratio on the keyframe
axis, is the method's default variant itself, so the axes share one run. Optical flow reads
neither poses nor depth: on those axes it is its single default run, a flat reference line.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from labelprop.propagation.table2_runs import OURS
from labelprop.propagation.variant import with_depth_shift, with_pose_noise, with_split_ratio

if TYPE_CHECKING:
    import pandas as pd

# ours first, then its ablation without the refined terms, then the baseline it must beat
METHODS = (OURS, "projection", "optical_flow")
PROTOCOLS = ("keyframes", "dense")  # the paper's first, as Table II lists them
READS_NEITHER_POSES_NOR_DEPTH = ("optical_flow",)
# experiment.robustness key -> (axis, unit of its x value)
AXES = {
    "translation_cm": ("pose translation", "cm"),
    "rotation_deg": ("pose rotation", "deg"),
    "shift_px": ("misregistration", "px"),
    "split_ratio": ("keyframe spacing", "s"),
}
KEYFRAME_AXIS = AXES["split_ratio"][0]
PERTURB = {
    "translation_cm": lambda variant, value: with_pose_noise(variant, value, 0.0),
    "rotation_deg": lambda variant, value: with_pose_noise(variant, 0.0, value),
    "shift_px": with_depth_shift,
}


def robustness_points(runs: dict[str, str], config: dict, split_ratio: float | None = None) -> list[dict]:
    """One {axis, unit, setting, method, variant, reference} per method of METHODS and value of
    each non-empty list of `config` (experiment.robustness); `runs`: method -> default variant.

    setting is the configured value (a ratio on the keyframe axis, None for a reference run);
    a ratio equal to `split_ratio` (split.ratio) is the default variant itself."""
    missing = [m for m in METHODS if m not in runs]
    if missing:
        raise ValueError(
            f"robustness curves need the propagation methods {missing}, which this workflow does not define"
        )
    points = []
    for key, (axis, unit) in AXES.items():
        values = list(config.get(key) or [])
        if len(set(values)) != len(values):
            raise ValueError(f"experiment.robustness.{key} repeats a value: {values}")
        for method in METHODS if values else ():
            if key == "split_ratio":
                for value in values:
                    variant = with_split_ratio(runs[method], float(value), split_ratio)
                    points.append(_point(axis, unit, float(value), method, variant))
            elif method in READS_NEITHER_POSES_NOR_DEPTH:
                points.append(_point(axis, unit, None, method, runs[method], reference=True))
            else:
                points.extend(_point(axis, unit, value, method, PERTURB[key](runs[method], value)) for value in values)
    return points


def _point(axis: str, unit: str, setting, method: str, variant: str, reference: bool = False) -> dict:
    return {
        "axis": axis,
        "unit": unit,
        "setting": setting,
        "method": method,
        "variant": variant,
        "reference": reference,
    }


def unique_runs(points: list[dict]) -> list[dict]:
    """The distinct {method, variant} of `points`, in order: a run several axes share is evaluated once."""
    seen = dict.fromkeys((p["method"], p["variant"]) for p in points)
    return [{"method": m, "variant": v} for m, v in seen]


def keyframe_spacing_s(timestamps: list[float]) -> float:
    """Mean seconds between consecutive propagation keyframes (NaN with fewer than two)."""
    times = np.sort(np.asarray(timestamps, dtype=np.float64))
    return float(np.diff(times).mean()) if len(times) > 1 else float("nan")


def robustness_table(
    records: list[dict], points: list[dict], class_names, spacing_s: dict[float, float] | None = None
) -> "pd.DataFrame":
    """Sequence-mean scores (%) with 95 % t intervals over sequences, one row per point
    and protocol, in axis order (AXES), then protocol (PROTOCOLS), method (METHODS) and value.

    records: {sequence, method, variant, protocol, confusion or confusions}, each run once (as
    labelprop.evaluation.table2.propagation_table reads them; a run listed twice would count its
    sequences twice in the interval); spacing_s: split ratio -> mean seconds between
    propagation keyframes, the x value of the keyframe spacing axis."""
    # here, not at the top: the workflow plans its jobs from this module's points, and scipy and
    # pandas (Table II's statistics) would cost every `snakemake` start over a second
    import pandas as pd

    from labelprop.evaluation.table2 import SUMMARY_METRICS, propagation_table

    keys = [(r["sequence"], r["method"], r["variant"], r["protocol"]) for r in records]
    repeated = sorted({k for k in keys if keys.count(k) > 1})
    if repeated:
        raise ValueError(
            f"records list the run {repeated[0]} more than once; give each (sequence, method, variant, protocol) once"
        )
    table = propagation_table(records, class_names)
    means = table[table["sequence"] == "mean"]
    sequences = pd.DataFrame(records).groupby(["protocol", "method", "variant"])["sequence"].nunique()
    columns = [c for m in SUMMARY_METRICS for c in (m, f"{m}_ci_low", f"{m}_ci_high")]
    rows = []
    for point in points:
        found = means[(means["method"] == point["method"]) & (means["variant"] == point["variant"])]
        if found.empty:
            raise ValueError(f"no evaluated run of {point['method']} {point['variant']} for the {point['axis']} axis")
        value = point["setting"]
        if point["axis"] == KEYFRAME_AXIS:
            value = (spacing_s or {}).get(value, float("nan"))
        for _, mean in found.iterrows():
            rows.append(
                {
                    "axis": point["axis"],
                    "value": np.nan if value is None else float(value),
                    "unit": point["unit"],
                    "method": point["method"],
                    "protocol": mean["protocol"],
                    **{c: float(mean[c]) for c in columns},
                    "sequences": int(sequences[(mean["protocol"], point["method"], point["variant"])]),
                    "reference": bool(point["reference"]),
                    "setting": np.nan if point["setting"] is None else float(point["setting"]),
                    "variant": point["variant"],
                }
            )
    out = pd.DataFrame(rows)
    order = {"axis": [a for a, _ in AXES.values()], "protocol": list(PROTOCOLS), "method": list(METHODS)}
    ranks = {
        f"_{k}": out[k].map({name: i for i, name in enumerate(names)}).fillna(len(names)) for k, names in order.items()
    }
    out = out.assign(**ranks).sort_values([*ranks, "value"], kind="stable")
    return out.drop(columns=list(ranks)).reset_index(drop=True)

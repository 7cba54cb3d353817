"""Synthetic against real: the sensor-realism table and the reference file it compares with.

The table sets each statistic of the rendered frame stores (and of the clean world) beside the
real reference of config/realism/reference.yaml, with a verdict per statistic; the reference
file itself is written here too, so what it holds and how the table reads it stay together.
"""

from __future__ import annotations

import json
import math
from typing import Sequence

from labelprop.realism.statistics import (
    DESCRIPTIONS,
    STATISTICS,
    SensorStatistics,
    keyframe_spacing_from_table,
    mean_over,
)

REFERENCE_SIZE = (640, 480)  # the Kinect frames the reference was measured on (7-Scenes)
PER_PIXEL = ("depth_color_edge_offset_px", "color_sharpness")  # statistics that change with the image size


def format_value(value: float) -> str:
    """Fixed formatting (4 significant digits) so tables are byte-identical run to run."""
    return "nan" if value is None or math.isnan(value) else f"{value:.4g}"


def within_tolerance(synthetic: float, real: float, tolerance: float) -> str:
    """'yes' when synthetic lies within `tolerance` (relative) of real, 'no' when not, 'n/a'
    when either is unknown."""
    if math.isnan(synthetic) or math.isnan(real) or real == 0:
        return "n/a"
    return "yes" if abs(synthetic / real - 1.0) <= tolerance + 1e-12 else "no"


def comparison_table(
    synthetic: Sequence[SensorStatistics],
    clean: Sequence[SensorStatistics],
    realism_config: dict,
    size: tuple[int, int] | None = None,
):
    """The sensor realism table: per statistic the real reference, the mean over the synthetic
    sequences, the same on the clean world, their ratio and whether it is within tolerance;
    and the notes (source of the reference, every statistic outside tolerance, NaN reasons).
    Returns (DataFrame, notes). Values are not rounded here: the table writers format them."""
    import pandas as pd

    reference, tolerance = realism_config["reference"], float(realism_config["tolerance"])
    ours, theirs = mean_over(synthetic), mean_over(clean)
    rows, outside = [], []
    for name in STATISTICS:
        real = float(reference[name]) if reference[name] is not None else math.nan
        ratio = ours[name] / real if not (math.isnan(real) or real == 0) else math.nan
        verdict = within_tolerance(ours[name], real, tolerance)
        rows.append(
            {
                "statistic": name,
                "real_reference": real,
                "synthetic": ours[name],
                "synthetic_clean": theirs[name],
                "ratio": ratio,
                "within_tolerance": verdict,
            }
        )
        if verdict == "no":
            direction = "above" if ratio > 1 else "below"
            outside.append(
                f"- {name} ({DESCRIPTIONS[name]}): synthetic {format_value(ours[name])} is {format_value(ratio)}x "
                f"the real {format_value(real)}, {direction} the +/-{tolerance:.0%} tolerance "
                f"(clean world: {format_value(theirs[name])})."
                + (f" Why: {realism_config['known_gaps'][name]}" if name in realism_config["known_gaps"] else "")
            )
    source = realism_config["source"]
    notes = [
        f"Real reference: {source['dataset']}; {source['frames']}; measured {source['date']} with "
        f"`{source['command']}`. seconds_between_keyframes: {source['keyframes']}.",
        f"synthetic: mean over the experiment's {len(synthetic)} propagation sequences "
        f"({realism_config['sample_frames']} frames sampled from each); "
        "synthetic_clean: the same sequences rendered with "
        "the clean world (SyntheticSettings defaults at the experiment's size), "
        f"at most {realism_config['clean_frames']} "
        f"frames each. ratio = synthetic / real; within_tolerance: |ratio - 1| <= {tolerance:g}.",
    ]
    if size is not None and tuple(size) != REFERENCE_SIZE:
        notes.append(
            f"The synthetic frames are {size[0]}x{size[1]}, the reference's {REFERENCE_SIZE[0]}x{REFERENCE_SIZE[1]}: "
            f"{' and '.join(PER_PIXEL)} are per pixel and change with the image size."
        )
    if outside:
        notes.append("Outside tolerance:\n" + "\n".join(outside))
    reasons = []
    for label, group in (("synthetic", synthetic), ("synthetic_clean", clean)):
        for stats in group:
            reasons += [f"- {label} {stats.name}: {name} is NaN ({why})" for name, why in sorted(stats.reasons.items())]
    if reasons:
        notes.append("Not computed:\n" + "\n".join(reasons))
    return pd.DataFrame(rows), "\n\n".join(notes)


def reference_yaml(stats: SensorStatistics, command: str, date: str, dataset: str) -> str:
    """The text of config/realism/reference.yaml: the statistics of one real recording, with
    where they came from. A recording without annotations (7-Scenes) takes the keyframe spacing
    from paper 1's Table I (SUN3D, annotated at 30 Hz), and says so."""
    from labelprop.config.realism import RealismConfig
    from labelprop.paper_numbers import PAPER1_TABLE1

    values = dict(stats.values)
    keyframes = f"measured on {dataset}"
    if math.isnan(values["seconds_between_keyframes"]):
        values["seconds_between_keyframes"] = keyframe_spacing_from_table(PAPER1_TABLE1)
        rows = ", ".join(f"{name} {frames}/{kf}" for name, (frames, kf, *_rest) in PAPER1_TABLE1.items())
        keyframes = (
            "not in the recording (it has no annotations): paper 1 Table I (SUN3D), mean over its 8 sequences of "
            f"frames / KF-all / 30 Hz ({rows})"
        )
    defaults = RealismConfig()
    frames = (
        f"{stats.frames_sampled} of {stats.frames_total} frames sampled evenly for the image statistics; "
        f"all {stats.frames_total} poses for the motion"
    )

    def quote(text):  # a JSON string is a valid YAML scalar
        return json.dumps(text)

    lines = [
        "# Real-sensor reference of the synthetic frames (labelprop.realism, docs/realism.md).",
        "# Written by the command in source.command; the workflow's results/tables/sensor_realism.md",
        "# compares every synthetic sequence with these numbers.",
        f"tolerance: {defaults.tolerance}  # relative: |synthetic / real - 1| <= tolerance matches",
        f"sample_frames: {defaults.sample_frames}  # frames sampled per synthetic sequence for the image statistics",
        f"clean_frames: {defaults.clean_frames}  # frames rendered per sequence for the clean-world column",
        "reference:",
        *[f"  {name}: {values[name]:.6g}  # {DESCRIPTIONS[name]}" for name in STATISTICS],
        "source:",
        f"  dataset: {quote(dataset)}",
        f"  frames: {quote(frames)}",
        f"  date: {quote(date)}",
        f"  command: {quote(command)}",
        f"  keyframes: {quote(keyframes)}",
    ]
    return "\n".join(lines) + "\n"

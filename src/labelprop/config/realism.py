"""Schema of the `realism` group: real-sensor reference statistics the synthetic frames are compared with."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Dict

from labelprop.config.bounds import bounded


@dataclass
class RealismValues:
    """Reference sensor statistics (labelprop.realism.statistics; NaN = not measured)."""

    depth_missing_fraction: float = math.nan  # fraction of pixels with depth 0
    depth_noise_std_mm_at_2m: float = math.nan  # median residual std (mm) of 7x7 plane fits on depth 1.5-2.5 m
    depth_color_edge_offset_px: float = (
        math.nan
    )  # median distance (px) from depth edges to the nearest Canny colour edge
    translation_per_frame_mm: float = math.nan  # median camera translation between consecutive frames (mm)
    rotation_per_frame_deg: float = math.nan  # median camera rotation between consecutive frames (degrees)
    color_sharpness: float = math.nan  # variance of the Laplacian of grey, mean over sampled frames
    seconds_between_keyframes: float = math.nan  # mean seconds between annotated keyframes


@dataclass
class RealismSource:
    """Where the reference numbers come from."""

    dataset: str = ""  # the real recording the image and motion statistics were measured on
    frames: str = ""  # which of its frames were used
    date: str = ""  # when they were measured (UTC)
    command: str = ""  # the command that measured them and wrote this file
    keyframes: str = ""  # where seconds_between_keyframes comes from (the real recording has no annotations)


@dataclass
class RealismConfig:
    # relative: a synthetic statistic within this fraction of the real one matches
    tolerance: float = bounded(0.25, ge=0.0)
    # frames sampled evenly per sequence for the image statistics of the realism table
    sample_frames: int = bounded(30, ge=1)
    # frames rendered per sequence for the clean-world column (at most the sequence's frames)
    clean_frames: int = bounded(30, ge=1)
    reference: RealismValues = field(
        default_factory=RealismValues
    )  # real-sensor values (config/realism/reference.yaml)
    source: RealismSource = field(default_factory=RealismSource)  # provenance of the reference values
    known_gaps: Dict[str, str] = field(
        default_factory=dict
    )  # statistic -> why it may stay outside tolerance (printed under the table when it does)

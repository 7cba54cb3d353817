"""Schema of the `segmentation` config group: temporally consistent segments (paper 2, section 3)
against a streaming video-segmentation baseline (StreamGBH), and the Table 1 metrics."""

from __future__ import annotations

from dataclasses import dataclass, field

from labelprop.config.bounds import bounded


@dataclass(frozen=True)
class FelzenszwalbConfig:
    """Per-frame graph-based segmentation (Felzenszwalb & Huttenlocher, skimage)."""

    scale: float = bounded(300.0, gt=0.0)  # k: larger -> larger segments
    sigma: float = bounded(0.8, ge=0.0)  # Gaussian pre-smoothing, pixels
    min_size: int = bounded(600, ge=0)  # smallest segment in pixels at 640x480 (scaled with the image area)


@dataclass(frozen=True)
class MatchingConfig:
    """Graph matching of frame t+1's segments to frame t's through the 3D transform (3.2-3.3)."""

    min_depth_m: float = bounded(0.1, ge=0.0)  # depth outside [min, max] is treated as missing (no correspondence)
    max_depth_m: float = bounded(10.0, gt=0.0)
    # a back-projected pixel is occluded in frame t when its depth exceeds t's by this fraction
    occlusion_tolerance: float = bounded(0.05, ge=0.0)
    carry_disappearing: bool = True  # case 3: propagate segments of t that vanish from t+1 by the 3D transform
    # carried fragments smaller than this (pixels at 640x480) are registration noise, dropped
    min_carried_size: int = bounded(100, ge=0)


@dataclass(frozen=True)
class StreamGBHConfig:
    """Streaming hierarchical graph-based video segmentation baseline (Xu, Xiong, Corso 2012)."""

    window: int = bounded(5, ge=1)  # frames per streaming window
    base_scale: float = bounded(40.0, gt=0.0)  # FH k of the per-frame level-0 over-segmentation
    base_min_size: int = bounded(60, ge=0)  # level-0 smallest region, pixels at 640x480 (scaled with the area)
    levels: int = bounded(12, ge=1)  # hierarchy levels above level 0
    level_scale: float = bounded(0.08, gt=0.0)  # FH threshold of level 1 on the chi-squared histogram distance
    level_growth: float = bounded(1.4, gt=0.0)  # each level's threshold is this times the previous one
    histogram_bins: int = bounded(8, ge=1)  # bins per Lab channel of the region colour histograms
    # hierarchy level written out; -1 = the level whose mean segments per frame is closest to ours
    level: int = bounded(-1, ge=-1)


@dataclass(frozen=True)
class MetricsConfig:
    """Xu & Corso's supervoxel benchmark metrics against ground-truth segments (object instances)."""

    # a ground-truth boundary pixel counts as recalled within this distance
    boundary_tolerance_px: int = bounded(1, ge=0)
    # UE and accuracy average over ground-truth segments of at least this many pixels at 640x480
    min_gt_size: int = bounded(1000, ge=0)


@dataclass(frozen=True)
class SegmentationConfig:
    method: str = "consistent"  # segmentation later stages (semantic transfer) read: consistent | streamgbh
    felzenszwalb: FelzenszwalbConfig = field(default_factory=FelzenszwalbConfig)
    matching: MatchingConfig = field(default_factory=MatchingConfig)
    streamgbh: StreamGBHConfig = field(default_factory=StreamGBHConfig)
    metrics: MetricsConfig = field(default_factory=MetricsConfig)
    figure_frames: int = bounded(4, ge=1)  # frames shown in the Fig. 3-like figure, spread over the sequence

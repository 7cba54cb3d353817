"""Schema of the `segmentation` config group: temporally consistent segments (paper 2, section 3)
against a streaming video-segmentation baseline (StreamGBH), and the Table 1 metrics."""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class FelzenszwalbConfig:
    """Per-frame graph-based segmentation (Felzenszwalb & Huttenlocher, skimage)."""

    scale: float = 300.0  # k: larger -> larger segments
    sigma: float = 0.8  # Gaussian pre-smoothing, pixels
    min_size: int = 600  # smallest segment in pixels at 640x480 (scaled with the image area)


@dataclass(frozen=True)
class MatchingConfig:
    """Graph matching of frame t+1's segments to frame t's through the 3D transform (3.2-3.3)."""

    min_depth_m: float = 0.1  # depth outside [min, max] is treated as missing (no correspondence)
    max_depth_m: float = 10.0
    occlusion_tolerance: float = (
        0.05  # a back-projected pixel is occluded in frame t when its depth exceeds t's by this fraction
    )
    carry_disappearing: bool = True  # case 3: propagate segments of t that vanish from t+1 by the 3D transform
    min_carried_size: int = (
        100  # carried fragments smaller than this (pixels at 640x480) are registration noise, dropped
    )


@dataclass(frozen=True)
class StreamGBHConfig:
    """Streaming hierarchical graph-based video segmentation baseline (Xu, Xiong, Corso 2012)."""

    window: int = 5  # frames per streaming window
    base_scale: float = 40.0  # FH k of the per-frame level-0 over-segmentation
    base_min_size: int = 60  # level-0 smallest region, pixels at 640x480 (scaled with the area)
    levels: int = 12  # hierarchy levels above level 0
    level_scale: float = 0.08  # FH threshold of level 1 on the chi-squared histogram distance
    level_growth: float = 1.4  # each level's threshold is this times the previous one
    histogram_bins: int = 8  # bins per Lab channel of the region colour histograms
    level: int = -1  # hierarchy level written out; -1 = the level whose mean segments per frame is closest to ours


@dataclass(frozen=True)
class MetricsConfig:
    """Xu & Corso's supervoxel benchmark metrics against ground-truth segments (object instances)."""

    boundary_tolerance_px: int = 1  # a ground-truth boundary pixel counts as recalled within this distance
    min_gt_size: int = (
        1000  # UE and accuracy average over ground-truth segments of at least this many pixels at 640x480
    )


@dataclass(frozen=True)
class SegmentationConfig:
    method: str = "consistent"  # segmentation later stages (semantic transfer) read: consistent | streamgbh
    felzenszwalb: FelzenszwalbConfig = field(default_factory=FelzenszwalbConfig)
    matching: MatchingConfig = field(default_factory=MatchingConfig)
    streamgbh: StreamGBHConfig = field(default_factory=StreamGBHConfig)
    metrics: MetricsConfig = field(default_factory=MetricsConfig)
    figure_frames: int = 4  # frames shown in the Fig. 3-like figure, spread over the sequence

"""Schema of the `superpixels` config group: the over-segmentation each frame's unary is pooled over."""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class SlicConfig:
    n_segments: int = 600  # target number of superpixels per frame (at full resolution; scaled with work_scale^2)
    compactness: float = 10.0  # colour vs space trade-off of SLIC (higher = more regular)
    sigma: float = 1.0  # Gaussian pre-smoothing, pixels


@dataclass(frozen=True)
class FelzenszwalbConfig:
    scale: float = 200.0  # Felzenszwalb-Huttenlocher k: larger = larger segments
    sigma: float = 0.8  # Gaussian pre-smoothing, pixels
    min_size: int = 60  # segments smaller than this (pixels, at full resolution) are merged away


@dataclass(frozen=True)
class PlanesConfig:
    """Dominant-plane boundaries from depth (the MCG + planes replacement of paper 1, III-A)."""

    base: str = "felzenszwalb"  # over-segmentation whose boundaries are augmented: felzenszwalb | slic
    stride: int = 4  # normals, Manhattan axes and RANSAC run on every stride-th pixel
    angle_deg: float = 12.0  # normal-to-axis tolerance for Manhattan alignment and plane membership
    distance_m: float = 0.03  # RANSAC inlier distance to a plane, metres
    ransac_iterations: int = 200  # Open3D segment_plane iterations per plane
    max_planes: int = 8  # planes extracted per frame at most
    min_plane_fraction: float = (
        0.03  # a plane (and each of its connected regions) covers at least this fraction of the image
    )
    merge_color: float = (
        12.0  # adjacent superpixels on the same plane merge when their mean CIE-Lab colours differ less
    )
    max_depth_jump: float = (
        0.03  # depth edge (no normal) where neighbours differ by more than this x z^2 x stride, metres
    )


@dataclass(frozen=True)
class SuperpixelsConfig:
    method: str = "planes"  # slic | felzenszwalb | planes (ours: graph-based segments + dominant-plane boundaries)
    work_scale: float = (
        0.5  # segment the frame resized by this factor, ids upsampled back (0.5: 640x480 -> 320x240; speed)
    )
    seed: int = 0  # seeds RANSAC, so runs are reproducible
    slic: SlicConfig = field(default_factory=SlicConfig)
    felzenszwalb: FelzenszwalbConfig = field(default_factory=FelzenszwalbConfig)
    planes: PlanesConfig = field(default_factory=PlanesConfig)

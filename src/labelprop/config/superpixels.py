"""Schema of the `superpixels` config group: the over-segmentation each frame's unary is pooled over."""

from __future__ import annotations

from dataclasses import dataclass, field

from labelprop.config.bounds import bounded


@dataclass(frozen=True)
class SlicConfig:
    # target number of superpixels per frame (at full resolution; scaled with work_scale^2)
    n_segments: int = bounded(600, ge=1)
    compactness: float = bounded(10.0, gt=0.0)  # colour vs space trade-off of SLIC (higher = more regular)
    sigma: float = bounded(1.0, ge=0.0)  # Gaussian pre-smoothing, pixels


@dataclass(frozen=True)
class FelzenszwalbConfig:
    scale: float = bounded(200.0, gt=0.0)  # Felzenszwalb-Huttenlocher k: larger = larger segments
    sigma: float = bounded(0.8, ge=0.0)  # Gaussian pre-smoothing, pixels
    min_size: int = bounded(60, ge=0)  # segments smaller than this (pixels, at full resolution) are merged away


@dataclass(frozen=True)
class PlanesConfig:
    """Dominant-plane boundaries from depth (the MCG + planes replacement of paper 1, III-A)."""

    base: str = "felzenszwalb"  # over-segmentation whose boundaries are augmented: felzenszwalb | slic
    stride: int = bounded(4, ge=1)  # normals, Manhattan axes and RANSAC run on every stride-th pixel
    # normal-to-axis tolerance for Manhattan alignment and plane membership
    angle_deg: float = bounded(12.0, gt=0.0, le=90.0)
    distance_m: float = bounded(0.03, gt=0.0)  # RANSAC inlier distance to a plane, metres
    ransac_iterations: int = bounded(200, ge=1)  # Open3D segment_plane iterations per plane
    max_planes: int = bounded(8, ge=0)  # planes extracted per frame at most
    # a plane (and each of its connected regions) covers at least this fraction of the image
    min_plane_fraction: float = bounded(0.03, ge=0.0, le=1.0)
    # adjacent superpixels on the same plane merge when their mean CIE-Lab colours differ less
    merge_color: float = bounded(12.0, ge=0.0)
    # depth edge (no normal) where neighbours differ by more than this x z^2 x stride, metres
    max_depth_jump: float = bounded(0.03, gt=0.0)


@dataclass(frozen=True)
class SuperpixelsConfig:
    method: str = "planes"  # slic | felzenszwalb | planes (ours: graph-based segments + dominant-plane boundaries)
    # segment the frame resized by this factor, ids upsampled back (0.5: 640x480 -> 320x240; speed)
    work_scale: float = bounded(0.5, gt=0.0)
    seed: int = bounded(0, ge=0)  # seeds RANSAC, so runs are reproducible
    slic: SlicConfig = field(default_factory=SlicConfig)
    felzenszwalb: FelzenszwalbConfig = field(default_factory=FelzenszwalbConfig)
    planes: PlanesConfig = field(default_factory=PlanesConfig)

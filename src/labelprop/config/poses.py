"""Schemas of the poses stage's config groups, one per job that reads them:

    poses     which trajectory later stages read, and the trajectory-error table (poses_error, poses_table)
    odometry  how a trajectory is estimated (poses_estimate passes it whole)

So choosing `poses.method` or the table re-estimates nothing, and an estimation knob reruns only
the estimates. Frozen: the library receives them as values (labelprop.config.structured builds
them from the composed dicts).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import List

from labelprop.config.bounds import bounded


@dataclass(frozen=True)
class FeaturesConfig:
    """Paper 2, section 3.1: Shi-Tomasi corners tracked by pyramidal Lucas-Kanade plus keypoint matches."""

    max_corners: int = bounded(400, ge=1)  # Shi-Tomasi corners detected on each reference frame
    # goodFeaturesToTrack qualityLevel (fraction of the best corner score)
    corner_quality: float = bounded(0.01, gt=0.0, le=1.0)
    corner_min_distance: int = bounded(10, ge=0)  # minimum pixel spacing between corners
    lk_window: int = bounded(21, ge=1)  # Lucas-Kanade window side in pixels
    lk_levels: int = bounded(3, ge=0)  # pyramid levels above the full image
    lk_max_error_px: float = bounded(1.0, gt=0.0)  # forward-backward tracking error above which a track is dropped
    descriptor: str = "sift"  # sift | orb | none (SURF, the paper's choice, is not free)
    max_keypoints: int = bounded(600, ge=1)  # keypoints kept per frame
    # detect keypoints on the image scaled by this (SIFT's first octave upsamples x2)
    descriptor_scale: float = bounded(0.5, gt=0.0)
    # Lowe's ratio test on the two nearest neighbours of the KD-tree (FLANN) search
    ratio: float = bounded(0.8, gt=0.0, le=1.0)
    flann_checks: int = bounded(32, ge=1)  # leaves visited per FLANN query (speed/accuracy of the approximate search)
    # fallback: match keypoints only when the tracked corners give too few inliers | always: on
    # every frame (slower, docs/poses.md)
    keypoints: str = "fallback"


@dataclass(frozen=True)
class RansacConfig:
    iterations: int = bounded(300, ge=1)  # rigid-transform hypotheses, each from 3 random 3D correspondences
    threshold_m: float = bounded(0.02, gt=0.0)  # 3D distance under which a correspondence is an inlier, metres
    min_inliers: int = bounded(25, ge=1)  # fewer inliers than this -> ICP fallback
    min_inlier_ratio: float = bounded(0.2, ge=0.0, le=1.0)  # ... or a smaller fraction of the correspondences than this
    refine_rounds: int = bounded(3, ge=0)  # Kabsch re-fits on the inlier set, re-selecting inliers each round
    seed: int = bounded(0, ge=0)  # random generator seed: runs are reproducible


@dataclass(frozen=True)
class IcpConfig:
    method: str = "point_to_plane"  # point_to_plane | colored (projective ICP of Open3D's tensor RGB-D odometry)
    # ICP runs on the depth and colour images resized by this (0.25: 640x480 -> 160x120)
    scale: float = bounded(0.25, gt=0.0)
    max_distance_m: float = bounded(0.05, gt=0.0)  # correspondences farther apart than this are outliers, metres
    # ICP iterations at most on the coarsest pyramid level (half, a quarter on the finer two)
    iterations: int = bounded(10, ge=1)
    # fraction of source points with a correspondence; below -> tracking lost
    min_fitness: float = bounded(0.3, ge=0.0, le=1.0)
    refine: bool = False  # also polish every RANSAC result with ICP (off = the paper: ICP only as fallback)


@dataclass(frozen=True)
class RgbdConfig:
    """Open3D's dense RGB-D odometry (the rgbd_odometry trajectory)."""

    # Open3D RGB-D odometry: depth difference for a valid correspondence
    max_depth_diff_m: float = bounded(0.07, gt=0.0)
    # Open3D RGB-D odometry runs on images scaled by this (full 640x480 costs ~0.4 s a frame)
    scale: float = bounded(0.5, gt=0.0)


@dataclass(frozen=True)
class OdometryConfig:
    """How the estimated trajectories (odometry, rgbd_odometry) are computed from a frame store."""

    # gt_first: estimated trajectories start at the first ground-truth pose where it exists, else
    # identity | identity
    anchor: str = "gt_first"
    min_depth_m: float = bounded(0.3, ge=0.0)  # depth outside [min, max] is treated as missing
    max_depth_m: float = bounded(4.0, gt=0.0)  # (upper bound of the trusted depth range)
    # frames with a smaller fraction of valid depth pixels are flagged, motion guessed
    min_valid_depth: float = bounded(0.1, ge=0.0, le=1.0)
    # mean absolute grey-level difference under which a frame repeats the last
    identical_threshold: float = bounded(0.05, ge=0.0)
    # per-frame motions beyond these are implausible at sensor rate -> tracking lost
    max_translation_m: float = bounded(0.3, gt=0.0)
    max_rotation_deg: float = bounded(30.0, gt=0.0)  # (rotation bound of a plausible per-frame motion)
    # keep matching against the last keyframe while it yields this many inliers (1e9 = pure frame-to-frame)
    keyframe_min_inliers: int = bounded(150, ge=0)
    keyframe_max_gap: int = bounded(30, ge=1)  # ... and for at most this many frames
    features: FeaturesConfig = field(default_factory=FeaturesConfig)
    ransac: RansacConfig = field(default_factory=RansacConfig)
    icp: IcpConfig = field(default_factory=IcpConfig)
    rgbd: RgbdConfig = field(default_factory=RgbdConfig)


@dataclass(frozen=True)
class PosesConfig:
    """Which trajectory later stages read, and the table comparing the estimated ones with gt."""

    method: str = "gt"  # trajectory later stages read: gt (frame store) | odometry (paper 2) | rgbd_odometry (Open3D)
    table_methods: List[str] = field(
        default_factory=lambda: ["odometry", "rgbd_odometry"]
    )  # compared with gt in tables/poses.*
    table: bool = True  # build tables/poses.* and the trajectory figures in `all` (covers every experiment sequence)
    rpe_delta_frames: int = bounded(1, ge=1)  # relative pose error between frames this far apart

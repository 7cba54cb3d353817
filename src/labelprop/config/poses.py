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


@dataclass(frozen=True)
class FeaturesConfig:
    """Paper 2, section 3.1: Shi-Tomasi corners tracked by pyramidal Lucas-Kanade plus keypoint matches."""

    max_corners: int = 400  # Shi-Tomasi corners detected on each reference frame
    corner_quality: float = 0.01  # goodFeaturesToTrack qualityLevel (fraction of the best corner score)
    corner_min_distance: int = 10  # minimum pixel spacing between corners
    lk_window: int = 21  # Lucas-Kanade window side in pixels
    lk_levels: int = 3  # pyramid levels above the full image
    lk_max_error_px: float = 1.0  # forward-backward tracking error above which a track is dropped
    descriptor: str = "sift"  # sift | orb | none (SURF, the paper's choice, is not free)
    max_keypoints: int = 600  # keypoints kept per frame
    descriptor_scale: float = 0.5  # detect keypoints on the image scaled by this (SIFT's first octave upsamples x2)
    ratio: float = 0.8  # Lowe's ratio test on the two nearest neighbours of the KD-tree (FLANN) search
    flann_checks: int = 32  # leaves visited per FLANN query (speed/accuracy of the approximate search)
    # fallback: match keypoints only when the tracked corners give too few inliers | always: on
    # every frame (slower, docs/poses.md)
    keypoints: str = "fallback"


@dataclass(frozen=True)
class RansacConfig:
    iterations: int = 300  # rigid-transform hypotheses, each from 3 random 3D correspondences
    threshold_m: float = 0.02  # 3D distance under which a correspondence is an inlier, metres
    min_inliers: int = 25  # fewer inliers than this -> ICP fallback
    min_inlier_ratio: float = 0.2  # ... or a smaller fraction of the correspondences than this
    refine_rounds: int = 3  # Kabsch re-fits on the inlier set, re-selecting inliers each round
    seed: int = 0  # random generator seed: runs are reproducible


@dataclass(frozen=True)
class IcpConfig:
    method: str = "point_to_plane"  # point_to_plane | colored (projective ICP of Open3D's tensor RGB-D odometry)
    scale: float = 0.25  # ICP runs on the depth and colour images resized by this (0.25: 640x480 -> 160x120)
    max_distance_m: float = 0.05  # correspondences farther apart than this are outliers, metres
    iterations: int = 10  # ICP iterations at most on the coarsest pyramid level (half, a quarter on the finer two)
    min_fitness: float = 0.3  # fraction of source points with a correspondence; below -> tracking lost
    refine: bool = False  # also polish every RANSAC result with ICP (off = the paper: ICP only as fallback)


@dataclass(frozen=True)
class RgbdConfig:
    """Open3D's dense RGB-D odometry (the rgbd_odometry trajectory)."""

    max_depth_diff_m: float = 0.07  # Open3D RGB-D odometry: depth difference for a valid correspondence
    scale: float = 0.5  # Open3D RGB-D odometry runs on images scaled by this (full 640x480 costs ~0.4 s a frame)


@dataclass(frozen=True)
class OdometryConfig:
    """How the estimated trajectories (odometry, rgbd_odometry) are computed from a frame store."""

    # gt_first: estimated trajectories start at the first ground-truth pose where it exists, else
    # identity | identity
    anchor: str = "gt_first"
    min_depth_m: float = 0.3  # depth outside [min, max] is treated as missing
    max_depth_m: float = 4.0  # (upper bound of the trusted depth range)
    min_valid_depth: float = 0.1  # frames with a smaller fraction of valid depth pixels are flagged, motion guessed
    identical_threshold: float = 0.05  # mean absolute grey-level difference under which a frame repeats the last
    max_translation_m: float = 0.3  # per-frame motions beyond these are implausible at sensor rate -> tracking lost
    max_rotation_deg: float = 30.0  # (rotation bound of a plausible per-frame motion)
    keyframe_min_inliers: int = (
        150  # keep matching against the last keyframe while it yields this many inliers (1e9 = pure frame-to-frame)
    )
    keyframe_max_gap: int = 30  # ... and for at most this many frames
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
    rpe_delta_frames: int = 1  # relative pose error between frames this far apart

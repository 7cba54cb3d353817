"""Schema of the `mapping` config group: segment features, probabilistic SVM, semantic transfer,
voxel fusion and the dense CRF of paper 2 (sections 3.4, 4 and 5.3)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Optional

from labelprop.config.bounds import bounded


@dataclass(frozen=True)
class MappingFramesConfig:
    """Which frames paper 2 maps and in which world frame (labelprop.mapping.frames)."""

    # motion: keyframes at least min_translation_m or min_rotation_deg apart on the estimated
    # trajectory (the paper's regime) | all: every frame (the consecutive regime)
    selection: str = "motion"
    min_translation_m: float = bounded(0.10, ge=0.0)
    min_rotation_deg: float = bounded(10.0, ge=0.0)
    # estimate: first camera at the origin, up from the surface normals, floor at z = 0 (as the
    # paper) | world: the trajectory's own frame (synthetic: z up, floor at 0)
    gravity: str = "estimate"
    gravity_frame_stride: int = bounded(2, ge=1)  # the up direction and floor come from every n-th mapped frame
    # pixel baseline (at 640 wide, scaled with the width) of the normals the up direction comes
    # from: wider than the features' (noisy depth tilts short-baseline normals; 3 px gave 2.5-10
    # degrees of error on the default scenes, 10 px under 0.5)
    gravity_normal_step: int = bounded(10, ge=1)


@dataclass(frozen=True)
class MappingFeaturesConfig:
    """Per-segment geometry and appearance features (labelprop.semantics.features)."""

    min_depth_m: float = bounded(0.1, ge=0.0)  # depth outside [min, max] counts as missing
    max_depth_m: float = bounded(10.0, gt=0.0)
    normal_step: int = bounded(3, ge=1)  # pixel baseline of the central differences that give surface normals
    floor_height: Optional[float] = (
        0.0  # world z of the floor (world z is up; synthetic scenes: 0); null = estimate per sequence
    )
    floor_percentile: float = bounded(1.0, ge=0.0, le=100.0)  # the estimate: this percentile of the sequence's world z


@dataclass(frozen=True)
class MappingClassifierConfig:
    """Probabilistic SVM over the 12 NYU classes (scikit-learn SVC, Platt probabilities)."""

    # leave_one_scene_out: a scene's SVM trains on the other mapping scenes' dense gt | keyframes:
    # on every scene's annotated keyframes | nyu_labelled: on NYU v2's 795 training images, Table 2
    # on its 654 test images
    protocol: str = "leave_one_scene_out"
    nyu_labelled_mat: Optional[str] = None  # nyu_labelled: path of nyu_depth_v2_labeled.mat
    nyu_splits_mat: Optional[str] = None  # nyu_labelled: path of NYU's splits.mat (trainNdxs / testNdxs)
    # nyu_labelled: every n-th training and test image (1 = the full 795 / 654)
    nyu_image_stride: int = bounded(1, ge=1)
    train_frame_stride: int = bounded(2, ge=1)  # leave_one_scene_out trains on every n-th frame of the other scenes
    max_train_segments: int = bounded(4000, ge=1)  # random subsample (seeded) of the training segments
    kernel: str = "rbf"
    C: float = bounded(10.0, gt=0.0)
    gamma: str = "scale"
    class_weight: Optional[str] = None  # null or balanced
    calibration_folds: int = bounded(3, ge=2)  # cross-validation folds of the sigmoid (Platt) probability calibration
    seed: int = bounded(0, ge=0)


@dataclass(frozen=True)
class MappingTransferConfig:
    c: float = bounded(0.5, ge=0.0)  # equation 2: y(t+1) += c * y(t) for segments whose id comes from frame t


@dataclass(frozen=True)
class MappingCrfConfig:
    """Fully connected CRF over voxels (equations 5-7), pydensecrf2 mean field."""

    iterations: int = bounded(5, ge=1)  # mean-field iterations
    appearance_weight: float = bounded(5.0, ge=0.0)  # w1
    appearance_theta_m: float = bounded(0.2, gt=0.0)  # theta_alpha, metres
    appearance_theta_color: float = bounded(20.0, gt=0.0)  # theta_beta, RGB units 0..255
    smoothness_weight: float = bounded(3.0, ge=0.0)  # w2
    smoothness_theta_m: float = bounded(0.08, gt=0.0)  # theta_gamma, metres
    # probabilities are clipped here before the log of equation 4
    probability_floor: float = bounded(1e-4, gt=0.0, lt=1.0)


@dataclass(frozen=True)
class MappingFigureConfig:
    """Rendered views of the maps (Fig. 4): voxels splatted into a virtual pinhole camera."""

    width: int = bounded(480, ge=1)
    height: int = bounded(360, ge=1)
    back_off_m: float = 1.0  # the virtual camera sits this far behind the middle frame's camera
    raise_m: float = 0.5  # and this far above it, looking at the same point


@dataclass(frozen=True)
class MappingConfig:
    frames: MappingFramesConfig = field(default_factory=MappingFramesConfig)
    voxel_size: float = bounded(0.05, gt=0.0)  # edge of the map's voxels, metres
    pixel_stride: int = bounded(2, ge=1)  # every n-th pixel along rows and columns of every frame is fused
    features: MappingFeaturesConfig = field(default_factory=MappingFeaturesConfig)
    classifier: MappingClassifierConfig = field(default_factory=MappingClassifierConfig)
    transfer: MappingTransferConfig = field(default_factory=MappingTransferConfig)
    crf: MappingCrfConfig = field(default_factory=MappingCrfConfig)
    figure: MappingFigureConfig = field(default_factory=MappingFigureConfig)

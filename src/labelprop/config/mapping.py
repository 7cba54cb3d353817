"""Schema of the `mapping` config group: segment features, probabilistic SVM, semantic transfer,
voxel fusion and the dense CRF of paper 2 (sections 3.4, 4 and 5.3)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Optional


@dataclass(frozen=True)
class MappingFramesConfig:
    """Which frames paper 2 maps and in which world frame (labelprop.mapping.frames)."""

    # motion: keyframes at least min_translation_m or min_rotation_deg apart on the estimated
    # trajectory (the paper's regime) | all: every frame (the consecutive regime)
    selection: str = "motion"
    min_translation_m: float = 0.10
    min_rotation_deg: float = 10.0
    # estimate: first camera at the origin, up from the surface normals, floor at z = 0 (as the
    # paper) | world: the trajectory's own frame (synthetic: z up, floor at 0)
    gravity: str = "estimate"
    gravity_frame_stride: int = 2  # the up direction and floor come from every n-th mapped frame
    # pixel baseline (at 640 wide, scaled with the width) of the normals the up direction comes
    # from: wider than the features' (noisy depth tilts short-baseline normals; 3 px gave 2.5-10
    # degrees of error on the default scenes, 10 px under 0.5)
    gravity_normal_step: int = 10


@dataclass(frozen=True)
class MappingFeaturesConfig:
    """Per-segment geometry and appearance features (labelprop.semantics.features)."""

    min_depth_m: float = 0.1  # depth outside [min, max] counts as missing
    max_depth_m: float = 10.0
    normal_step: int = 3  # pixel baseline of the central differences that give surface normals
    floor_height: Optional[float] = (
        0.0  # world z of the floor (world z is up; synthetic scenes: 0); null = estimate per sequence
    )
    floor_percentile: float = 1.0  # the estimate: this percentile of the sequence's world z


@dataclass(frozen=True)
class MappingClassifierConfig:
    """Probabilistic SVM over the 12 NYU classes (scikit-learn SVC, Platt probabilities)."""

    # leave_one_scene_out: a scene's SVM trains on the other mapping scenes' dense gt | keyframes:
    # on every scene's annotated keyframes | nyu_labelled: on NYU v2's 795 training images, Table 2
    # on its 654 test images
    protocol: str = "leave_one_scene_out"
    nyu_labelled_mat: Optional[str] = None  # nyu_labelled: path of nyu_depth_v2_labeled.mat
    nyu_splits_mat: Optional[str] = None  # nyu_labelled: path of NYU's splits.mat (trainNdxs / testNdxs)
    nyu_image_stride: int = 1  # nyu_labelled: every n-th training and test image (1 = the full 795 / 654)
    train_frame_stride: int = 2  # leave_one_scene_out trains on every n-th frame of the other scenes
    max_train_segments: int = 4000  # random subsample (seeded) of the training segments
    kernel: str = "rbf"
    C: float = 10.0
    gamma: str = "scale"
    class_weight: Optional[str] = None  # null or balanced
    calibration_folds: int = 3  # cross-validation folds of the sigmoid (Platt) probability calibration
    seed: int = 0


@dataclass(frozen=True)
class MappingTransferConfig:
    c: float = 0.5  # equation 2: y(t+1) += c * y(t) for segments whose id comes from frame t


@dataclass(frozen=True)
class MappingCrfConfig:
    """Fully connected CRF over voxels (equations 5-7), pydensecrf2 mean field."""

    iterations: int = 5  # mean-field iterations
    appearance_weight: float = 5.0  # w1
    appearance_theta_m: float = 0.2  # theta_alpha, metres
    appearance_theta_color: float = 20.0  # theta_beta, RGB units 0..255
    smoothness_weight: float = 3.0  # w2
    smoothness_theta_m: float = 0.08  # theta_gamma, metres
    probability_floor: float = 1e-4  # probabilities are clipped here before the log of equation 4


@dataclass(frozen=True)
class MappingFigureConfig:
    """Rendered views of the maps (Fig. 4): voxels splatted into a virtual pinhole camera."""

    width: int = 480
    height: int = 360
    back_off_m: float = 1.0  # the virtual camera sits this far behind the middle frame's camera
    raise_m: float = 0.5  # and this far above it, looking at the same point


@dataclass(frozen=True)
class MappingConfig:
    frames: MappingFramesConfig = field(default_factory=MappingFramesConfig)
    voxel_size: float = 0.05  # edge of the map's voxels, metres
    pixel_stride: int = 2  # every n-th pixel along rows and columns of every frame is fused
    features: MappingFeaturesConfig = field(default_factory=MappingFeaturesConfig)
    classifier: MappingClassifierConfig = field(default_factory=MappingClassifierConfig)
    transfer: MappingTransferConfig = field(default_factory=MappingTransferConfig)
    crf: MappingCrfConfig = field(default_factory=MappingCrfConfig)
    figure: MappingFigureConfig = field(default_factory=MappingFigureConfig)

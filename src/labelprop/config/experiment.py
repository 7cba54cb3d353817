"""Schema of the `experiment` group: which sequences, in which role, and the keyframe split."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import List, Optional

from labelprop.config.bounds import bounded
from labelprop.config.propagation import CrfConfig


@dataclass
class SequenceSpec:
    name: str = "???"
    # train | test | validation: paper 1's SegNet split (sequences 1-4 train, 5-8 test; validation
    # ones decide when a model trained to convergence stops, segnet.stopping); no default
    role: str = "???"
    frames: Optional[int] = bounded(None, ge=1)  # synthetic: frames to render (real data: all, or a limit)
    keyframes: Optional[int] = bounded(None, ge=1)  # synthetic: annotated keyframes (KF-all of Table I)
    # synthetic: extra annotated frames between the keyframes that only evaluate (Table II's
    # confidence intervals)
    evaluation_frames: int = bounded(0, ge=0)
    seed: int = bounded(0, ge=0)  # synthetic: the scene and trajectory seed
    labelled: bool = True  # false: no annotated keyframes (7-Scenes, TUM): no propagation, SegNet or tables
    paper_name: Optional[str] = None  # the paper's sequence this one stands for, for the tables


@dataclass
class SplitConfig:
    # fraction of keyframes that propagate, ceil(ratio x KF-all); the rest evaluate (default: paper 1's Table I split)
    ratio: float = bounded(0.75, gt=0.0, lt=1.0)
    seed: int = bounded(0, ge=0)  # with the sequence name, seeds which interior keyframes evaluate


@dataclass
class GridSweepConfig:
    """The `propagation_sweep` target (tables/propagation_sweep.*, not in `all`): projection over
    every superpixel method x occlusion mode x Potts weight listed here (by default crf.potts's)."""

    superpixels: List[str] = field(default_factory=lambda: ["slic", "felzenszwalb", "planes"])
    occlusion: List[str] = field(default_factory=lambda: ["depth", "zbuffer", "none"])
    potts: List[float] = bounded(default_factory=lambda: [CrfConfig.potts], ge=0.0)


@dataclass
class SweepsConfig:
    """Parameter sweeps in `all` (tables/sweep_<parameter>.*, figures/sweeps/<parameter>.png); empty = none."""

    # Potts weights b: one propagation run per value and method (experiment=sweep_potts)
    potts: List[float] = bounded(default_factory=list, ge=0.0)
    # split ratios (split.ratio's kind: fraction of keyframes that propagate; experiment=sweep_keyframes)
    split_ratio: List[float] = bounded(default_factory=list, gt=0.0, lt=1.0)
    methods: List[str] = field(default_factory=list)  # propagation methods swept (empty: every Table II method)
    grid: GridSweepConfig = field(default_factory=GridSweepConfig)


@dataclass
class RobustnessConfig:
    """Robustness curves in `all` (tables/robustness.*, figures/robustness.png; experiment=robustness); empty = none."""

    # pose noise: every camera pose moved this far (cm) in a random direction, no rotation
    translation_cm: List[float] = bounded(default_factory=list, ge=0.0)
    # pose noise: every camera pose turned this far (degrees) about a random axis, no translation
    rotation_deg: List[float] = bounded(default_factory=list, ge=0.0)
    # depth-to-colour misregistration: every depth map shifted this many pixels to the right
    shift_px: List[int] = bounded(default_factory=list, ge=0)
    # split ratios (split.ratio's kind); x = the mean seconds between propagation keyframes of each one's split
    split_ratio: List[float] = bounded(default_factory=list, gt=0.0, lt=1.0)


@dataclass
class ExperimentConfig:
    name: str = "???"  # the experiment's name, shown in tables and the report
    propagation_sequences: List[SequenceSpec] = field(default_factory=list)  # paper 1
    mapping_sequences: List[SequenceSpec] = field(default_factory=list)  # paper 2
    classifier_rooms: List[SequenceSpec] = field(
        default_factory=list
    )  # paper 2: more rooms that only train the segment classifier (leave_one_scene_out), as NYU's training images
    sweeps: SweepsConfig = field(default_factory=SweepsConfig)  # parameter sweeps of paper 1's propagation
    robustness: RobustnessConfig = field(
        default_factory=RobustnessConfig
    )  # accuracy against pose noise, misregistration and keyframe spacing
    mapping_ablation: bool = (
        False  # paper 2's Table 3 taken apart, every cell a cached job (experiment=mapping_ablation)
    )
    # Table 1 over every StreamGBH hierarchy level (total supervoxels against 3D UE, accuracy,
    # boundary recall, switch fraction; ours and the controls as points): about a minute per
    # scene, so off in the default run (experiment mapping_ablation turns it on)
    level_curve: bool = False
    # true: of paper 1's stages `all` builds Table III and its figure only (and what they read),
    # none of Table I/II, the propagation figures, calibration, realism or the review pages
    # (experiment=table3_power, sized for SegNet alone)
    table3_only: bool = False

"""The root schema: every key a composed config may have. Unknown keys fail at once."""

from __future__ import annotations

from dataclasses import dataclass, field

from labelprop.config.classes import ClassesConfig
from labelprop.config.dataset import DatasetConfig
from labelprop.config.experiment import ExperimentConfig, SplitConfig
from labelprop.config.mapping import MappingConfig
from labelprop.config.poses import OdometryConfig, PosesConfig
from labelprop.config.propagation import (
    CrfConfig,
    EveryKeyframeConfig,
    EvidenceConfig,
    OpticalFlowConfig,
    ProjectionConfig,
    PropagationConfig,
    RefinedConfig,
    UserLabelsConfig,
)
from labelprop.config.realism import RealismConfig
from labelprop.config.report import ReportConfig
from labelprop.config.segmentation import SegmentationConfig
from labelprop.config.segnet import SegnetConfig
from labelprop.config.superpixels import SuperpixelsConfig


@dataclass
class Config:
    results: str = "results"  # every artifact goes under this folder
    dataset: DatasetConfig = field(default_factory=DatasetConfig)
    classes: ClassesConfig = field(default_factory=ClassesConfig)
    experiment: ExperimentConfig = field(default_factory=ExperimentConfig)
    split: SplitConfig = field(default_factory=SplitConfig)
    poses: PosesConfig = field(default_factory=PosesConfig)
    odometry: OdometryConfig = field(default_factory=OdometryConfig)
    superpixels: SuperpixelsConfig = field(default_factory=SuperpixelsConfig)
    propagation: PropagationConfig = field(default_factory=PropagationConfig)
    crf: CrfConfig = field(default_factory=CrfConfig)
    projection: ProjectionConfig = field(default_factory=ProjectionConfig)
    projection_refined: RefinedConfig = field(default_factory=RefinedConfig)
    every_keyframe: EveryKeyframeConfig = field(default_factory=EveryKeyframeConfig)
    optical_flow: OpticalFlowConfig = field(default_factory=OpticalFlowConfig)
    evidence: EvidenceConfig = field(default_factory=EvidenceConfig)
    user_labels: UserLabelsConfig = field(default_factory=UserLabelsConfig)
    segnet: SegnetConfig = field(default_factory=SegnetConfig)
    segmentation: SegmentationConfig = field(default_factory=SegmentationConfig)
    mapping: MappingConfig = field(default_factory=MappingConfig)
    report: ReportConfig = field(default_factory=ReportConfig)
    realism: RealismConfig = field(default_factory=RealismConfig)

"""Schema of the `segnet` config group: paper 1's SegNet experiment (Sec. IV-B, Table III).

Its sub-groups follow the jobs that read them, so each rule passes whole groups:

    sets        segnet_trainsets   which propagated frames make the Prop training sets
    network     segnet_train       the architecture and the resolution it trains and predicts at
    training    segnet_train       the optimisation of one model
    compute     train, evaluate    where a job runs (results do not depend on it on CPU)
    evaluation  segnet_evaluate    how the test keyframes are predicted
    schedule    the DAG, Table III which models: training sets, seeds and iterations
    stopping    segnet_train, DAG  early stopping on the validation sequences (training to convergence)
    resources   SLURM              what a training job asks the cluster for

Frozen: the library receives them as values (labelprop.config.structured builds them).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import List, Optional

from labelprop.config.bounds import bounded


@dataclass(frozen=True)
class NetworkConfig:
    """SegNet's encoder (VGG16: widths 64..512, convolutions 2,2,3,3,3) and its input size."""

    widths: List[int] = bounded(default_factory=lambda: [12, 24, 48, 96], ge=1)  # encoder stage widths
    convs: List[int] = bounded(default_factory=lambda: [2, 2, 2, 2], ge=1)  # 3x3 convolutions per encoder stage
    width: int = bounded(96, ge=1)  # training / inference resolution (frames are resized; predictions upsampled back)
    height: int = bounded(64, ge=1)  # (training / inference height)


@dataclass(frozen=True)
class TrainingConfig:
    """How one model is optimised (paper 1: SGD, lr 0.001, median-frequency class balancing)."""

    batch_size: int = bounded(4, ge=1)  # images per iteration
    optimizer: str = "adam"  # sgd (SegNet's Caffe solver) | adam
    lr: float = bounded(0.001, gt=0.0)  # paper 1: 0.001
    lr_schedule: str = "poly"  # constant (paper 1) | poly | cosine: decay to 0 over the run
    lr_power: float = bounded(0.9, gt=0.0)  # exponent of the poly schedule
    momentum: float = bounded(0.9, ge=0.0, lt=1.0)  # sgd only
    weight_decay: float = bounded(0.0005, ge=0.0)  # L2 penalty on the weights
    hflip: bool = True  # random horizontal mirroring (seeded per iteration)
    class_balancing: str = "median_frequency"  # median_frequency (paper 1, SegNet) | none
    checkpoint_every: int = bounded(50, ge=1)  # iterations between checkpoints (resume after interruption)
    cache_images: bool = True  # keep resized training images in memory


@dataclass(frozen=True)
class ScheduleConfig:
    """Which models Table III trains: the training sets, the seeds and each set's iterations."""

    # iterations as in paper 1 (40k for GT, Prop-small, GT+Prop-small; 50k for the Prop-large sets)
    iterations_small: int = bounded(300, ge=1)  # GT, Prop-small, GT+Prop-small
    iterations_large: int = bounded(375, ge=1)  # Prop-large, GT+Prop-large
    # Table III's second column group: every set trains this many iterations, so a gain is not
    # just longer training; null: the paper's schedule only
    equal_iterations: Optional[int] = bounded(300, ge=1)
    # one model per seed (initial weights, batch order) and training set; Table III gives their mean and spread
    seeds: List[int] = bounded(default_factory=lambda: [0, 1, 2, 3, 4], ge=0)
    trainsets: List[str] = field(
        default_factory=lambda: ["gt", "prop-small", "prop-large", "gt+prop-small", "gt+prop-large"]
    )  # which of the five models to train


@dataclass(frozen=True)
class StoppingConfig:
    """Training to convergence instead of for a fixed count: every `validate_every` iterations the
    model is scored on the annotated frames of the experiment's validation sequences (role
    validation, never trained on or scored in a table); training stops after `patience` checks
    without a new best, or at `max_iterations`, and the model kept is the one of the best check.
    Table III then has one schedule, "until converged", in place of paper 1's and the equal budget."""

    validate_every: Optional[int] = bounded(None, ge=1)  # null: every set trains its schedule's iterations
    # what decides: iou (mean IoU on the validation frames, Table III's primary metric) | loss (the
    # class-weighted training objective, which rises long before IoU stops improving)
    criterion: str = "iou"
    patience: int = bounded(6, ge=1)  # checks without a better value before training stops
    max_iterations: int = bounded(2000, ge=1)  # the cap: no model trains longer
    min_improvement: float = bounded(0.0, ge=0.0)  # a check counts as better when it improves by more than this


@dataclass(frozen=True)
class TrainsetsConfig:
    """Paper 1's Prop training sets, drawn from the default projection run's labels (rule segnet_trainsets)."""

    prop_small_seed: int = bounded(0, ge=0)  # which frame of each propagation interval goes into Prop-small
    prop_large_every: int = bounded(5, ge=1)  # Prop-large: every n-th frame (paper 1: 5)


@dataclass(frozen=True)
class ComputeConfig:
    """Where training and prediction run; on CPU the models do not depend on it (bit-reproducible)."""

    device: str = "auto"  # auto (GPU if present) | cpu | cuda | cuda:N
    num_threads: int = bounded(1, ge=1)  # torch CPU threads (also the rule's threads); parallel jobs each get one core


@dataclass(frozen=True)
class EvaluationConfig:
    """Prediction of the test keyframes (rule segnet_evaluate)."""

    batch_size: int = bounded(8, ge=1)  # images per forward pass when predicting test keyframes


@dataclass(frozen=True)
class ResourcesConfig:
    """SLURM resources of a training job (Snakemake's executor plugins read them)."""

    train_mem_mb: int = bounded(3000, ge=1)  # memory of a training job
    train_runtime_min: int = bounded(30, ge=1)  # (minutes)


@dataclass(frozen=True)
class SegnetConfig:
    name: str = "cpu"  # the option's name (cpu | paper), shown in Table III
    network: NetworkConfig = field(default_factory=NetworkConfig)
    training: TrainingConfig = field(default_factory=TrainingConfig)
    schedule: ScheduleConfig = field(default_factory=ScheduleConfig)
    stopping: StoppingConfig = field(default_factory=StoppingConfig)
    sets: TrainsetsConfig = field(default_factory=TrainsetsConfig)
    compute: ComputeConfig = field(default_factory=ComputeConfig)
    evaluation: EvaluationConfig = field(default_factory=EvaluationConfig)
    resources: ResourcesConfig = field(default_factory=ResourcesConfig)
    figure_frames: int = bounded(3, ge=1)  # test keyframes shown in the Fig. 6 style figure

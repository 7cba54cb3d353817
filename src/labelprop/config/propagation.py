"""Schemas of the propagation stage's config groups (paper 1, III-B and IV-A), one per concern:

    propagation         which frames the propagation methods label
    crf                 the Potts CRF decode, shared by projection and the optical-flow baseline
    projection          how keyframe points reach frame k (occlusion test)
    projection_refined  what projection_refined adds (pixel votes, contrast, filled depth)
    every_keyframe      which other keyframes projection_every_keyframe reads, and how much each counts
    optical_flow        the optical-flow baseline's flow and unary
    evidence            which pixels a keyframe's labels reach, and what a user gets elsewhere

A rule passes whole groups (labelprop.propagation.config_groups.GROUPS_READ says which a method
reads), so editing a key reruns exactly the methods that read its group. Frozen: the library
receives them as values (labelprop.config.structured builds them from the composed dicts).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import List, Optional

from labelprop.config.bounds import bounded


@dataclass(frozen=True)
class FarnebackConfig:
    """cv2.calcOpticalFlowFarneback parameters (flow: farneback)."""

    pyr_scale: float = bounded(0.5, gt=0.0, lt=1.0)  # image scale between pyramid levels
    levels: int = bounded(5, ge=1)  # pyramid levels
    winsize: int = bounded(21, ge=1)  # averaging window, pixels
    iterations: int = bounded(3, ge=1)  # iterations per level
    poly_n: int = bounded(7, ge=1)  # neighbourhood of the polynomial expansion
    poly_sigma: float = bounded(1.5, gt=0.0)  # Gaussian sigma of the polynomial expansion


@dataclass(frozen=True)
class OpticalFlowConfig:
    """Optical-flow baseline (paper 1, IV-A, eq. 4); its labels are decoded by the `crf` group's CRF
    at the baseline's own Potts weight."""

    flow: str = "dis"  # dense flow k -> k-1: dis (OpenCV DIS) | farneback (paper 1: LDOF; TV-L1 needs opencv-contrib)
    # the baseline's own Potts weight b, chosen as ours' was, on the development split: the b of
    # its highest mean IoU in the Potts sweep (docs/report.md), on both protocols; null: the crf
    # group's. Planning reads it into the run's variant, which sets crf.potts for the job.
    potts: Optional[float] = bounded(0.5, ge=0.0)
    dis_preset: str = "medium"  # DIS preset: ultrafast | fast | medium
    farneback: FarnebackConfig = field(default_factory=FarnebackConfig)
    # joint HSV histogram bins (hue, saturation, value) for phi = 1 - chi2
    hsv_bins: List[int] = bounded(default_factory=lambda: [8, 4, 4], ge=1)
    combine: str = "sum"  # candidates of one class: sum their scores G | max: keep the best one


@dataclass(frozen=True)
class CrfConfig:
    """Potts CRF over a frame's pixels (paper 1, eq. 1) by alpha-expansion; projection and optical flow read it."""

    potts: float = bounded(2.5, ge=0.0)  # Potts weight b of the pairwise term (default: paper 1's)
    no_evidence: str = (
        "crf"  # pixels whose superpixel got no projected label: crf (the CRF's choice) | unknown (label 0)
    )
    # alpha-expansion passes over the labels (a second pass moves about 0.005 % of the pixels and
    # costs as much as the first: docs/speed.md)
    max_cycles: int = bounded(1, ge=1)
    # a pixel may take a label only within this many pixels of a superpixel with evidence for it
    band_px: int = bounded(3, ge=0)


@dataclass(frozen=True)
class ProjectionConfig:
    """Keyframe points projected into frame k (paper 1, III-B): which of them may vote."""

    # depth: z-buffer + depth-consistency test | zbuffer: nearest point only | none: every projected
    # point votes (the paper)
    occlusion: str = "depth"
    depth_tolerance_m: float = bounded(0.05, ge=0.0)  # depth test: |z_projected - z_measured| allowed, metres ...
    depth_tolerance_rel: float = bounded(0.03, ge=0.0)  # ... plus this fraction of the measured depth
    accept_missing_depth: bool = True  # depth test: a pixel without a depth measurement accepts the nearest point


@dataclass(frozen=True)
class RefinedConfig:
    """projection_refined (beyond the paper): the pixels' own votes and image edges may cut a superpixel."""

    # unary = -(F of the superpixel + vote_weight x the pixel's vote fraction V)
    vote_weight: float = bounded(1.0, ge=0.0)
    contrast: bool = True  # contrast-sensitive Potts: exp(-||dLab||^2 / 2<||dLab||^2>) times potts per pair
    max_cycles: int = bounded(1, ge=1)  # alpha-expansion passes (a second one changed no score on the default scenes)
    fill_depth_holes: bool = (
        True  # inpaint the keyframes' depth holes (windows, screens, dark patches) so their labels project too
    )


@dataclass(frozen=True)
class EveryKeyframeConfig:
    """projection_every_keyframe (beyond both papers): the keyframes a frame reads besides its two
    nearest, each weighted exp(-frames apart / time_scale_frames - angle / angle_scale_deg)
    (labelprop.propagation.every_keyframe). Chosen on the development split (experiment=dev,
    labelprop.studies.every_keyframe_sweep), never on the default experiment's sequences."""

    # frames between keyframe and frame over which the weight falls by e
    time_scale_frames: float = bounded(300.0, gt=0.0)
    angle_scale_deg: float = bounded(60.0, gt=0.0)  # angle between the viewing directions over which it falls by e
    max_keyframes: int = bounded(6, ge=2)  # keyframes read per frame, the two nearest included (cost grows with it)
    min_weight: float = bounded(0.05, ge=0.0, le=1.0)  # other keyframes weighing less are not read


@dataclass(frozen=True)
class EvidenceConfig:
    """Which pixels have keyframe evidence (labelprop.propagation.evidence_mask); every method reads it.
    The stored labels stay filled (Table II scores every pixel); what a user gets elsewhere is
    `user_labels.unseen`."""

    reach_px: int = bounded(8, ge=0)  # a pixel within this many pixels of a projected keyframe label has evidence
    # every pixel of a superpixel whose pixels receive projected labels to at least this share has evidence
    min_superpixel_share: float = bounded(0.5, ge=0.0, le=1.0)


@dataclass(frozen=True)
class UserLabelsConfig:
    """What a user gets where a pixel has no keyframe evidence: the review page, `labelprop review`
    and `labelprop export` read it, no propagation job does, so switching it reruns no propagation."""

    unseen: str = "unlabelled"  # pixels without evidence: unlabelled (class 0) | fill (the method's guess)


@dataclass(frozen=True)
class PropagationConfig:
    """Which frames the propagation methods label (every method reads this group's frame lists)."""

    # projection labels every n-th frame and every evaluation keyframe (1: every frame); Table II's
    # dense protocol scores these frames for every method, SegNet's Prop sets draw from them
    frame_every: int = bounded(5, ge=1)
    # Table II's dense protocol scores every n-th frame (a multiple of frame_every) and every
    # evaluation frame; its comparison rows label only those
    score_every: int = bounded(30, ge=1)
    # Table II's intervals within a sequence on the dense protocol: a block bootstrap over runs of
    # this many consecutive scored frames, as neighbouring frames are alike (keyframes protocol: 1)
    interval_block: int = bounded(5, ge=1)
    # one job per stretch between consecutive propagation keyframes where the keyframes are known
    # while the jobs are planned (a `labelprop` project): an annotation reruns only the stretches it
    # bounds. Elsewhere (the paper workflow, whose split comes from a job) one job per sequence.
    stretch_jobs: bool = True

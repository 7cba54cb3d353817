"""Schemas of the propagation stage's config groups (paper 1, III-B and IV-A), one per concern:

    propagation         which frames the propagation methods label
    crf                 the Potts CRF decode, shared by projection and the optical-flow baseline
    projection          how keyframe points reach frame k (occlusion test)
    projection_refined  what projection_refined adds (pixel votes, contrast, filled depth)
    optical_flow        the optical-flow baseline's flow and unary

A rule passes whole groups (labelprop.propagation.config_groups.GROUPS_READ says which a method
reads), so editing a key reruns exactly the methods that read its group. Frozen: the library
receives them as values (labelprop.config.structured builds them from the composed dicts).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import List


@dataclass(frozen=True)
class FarnebackConfig:
    """cv2.calcOpticalFlowFarneback parameters (flow: farneback)."""

    pyr_scale: float = 0.5  # image scale between pyramid levels
    levels: int = 5  # pyramid levels
    winsize: int = 21  # averaging window, pixels
    iterations: int = 3  # iterations per level
    poly_n: int = 7  # neighbourhood of the polynomial expansion
    poly_sigma: float = 1.5  # Gaussian sigma of the polynomial expansion


@dataclass(frozen=True)
class OpticalFlowConfig:
    """Optical-flow baseline (paper 1, IV-A, eq. 4); its labels are decoded by the `crf` group's CRF."""

    flow: str = "dis"  # dense flow k -> k-1: dis (OpenCV DIS) | farneback (paper 1: LDOF; TV-L1 needs opencv-contrib)
    dis_preset: str = "medium"  # DIS preset: ultrafast | fast | medium
    farneback: FarnebackConfig = field(default_factory=FarnebackConfig)
    hsv_bins: List[int] = field(
        default_factory=lambda: [8, 4, 4]
    )  # joint HSV histogram bins (hue, saturation, value) for phi = 1 - chi2
    combine: str = "sum"  # candidates of one class: sum their scores G | max: keep the best one


@dataclass(frozen=True)
class CrfConfig:
    """Potts CRF over a frame's pixels (paper 1, eq. 1) by alpha-expansion; projection and optical flow read it."""

    potts: float = 2.5  # Potts weight b of the pairwise term (paper 1: 2.5)
    no_evidence: str = (
        "crf"  # pixels whose superpixel got no projected label: crf (the CRF's choice) | unknown (label 0)
    )
    # alpha-expansion passes over the labels (a second pass moves about 0.005 % of the pixels and
    # costs as much as the first: docs/speed.md)
    max_cycles: int = 1
    band_px: int = 3  # a pixel may take a label only within this many pixels of a superpixel with evidence for it


@dataclass(frozen=True)
class ProjectionConfig:
    """Keyframe points projected into frame k (paper 1, III-B): which of them may vote."""

    # depth: z-buffer + depth-consistency test | zbuffer: nearest point only | none: every projected
    # point votes (the paper)
    occlusion: str = "depth"
    depth_tolerance_m: float = 0.05  # depth test: |z_projected - z_measured| allowed, metres ...
    depth_tolerance_rel: float = 0.03  # ... plus this fraction of the measured depth
    accept_missing_depth: bool = True  # depth test: a pixel without a depth measurement accepts the nearest point


@dataclass(frozen=True)
class RefinedConfig:
    """projection_refined (beyond the paper): the pixels' own votes and image edges may cut a superpixel."""

    vote_weight: float = 1.0  # unary = -(F of the superpixel + vote_weight x the pixel's vote fraction V)
    contrast: bool = True  # contrast-sensitive Potts: exp(-||dLab||^2 / 2<||dLab||^2>) times potts per pair
    max_cycles: int = 1  # alpha-expansion passes (a second one changed no score on the default scenes)
    fill_depth_holes: bool = (
        True  # inpaint the keyframes' depth holes (windows, screens, dark patches) so their labels project too
    )


@dataclass(frozen=True)
class PropagationConfig:
    """Which frames the propagation methods label (every method reads this group's frame lists)."""

    # projection labels every n-th frame and every evaluation keyframe (1: every frame); Table II's
    # dense protocol scores these frames for every method, SegNet's Prop sets draw from them
    frame_every: int = 5
    # Table II's dense protocol scores every n-th frame (a multiple of frame_every) and every
    # evaluation frame; its comparison rows label only those
    score_every: int = 30

"""Schema of the `propagation` config group: paper 1, III-B (projection unary + Potts CRF)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import List


@dataclass
class SweepConfig:
    """Variants built by the `propagation_sweep` target (tables/propagation_sweep.*), not by `all`."""

    superpixels: List[str] = field(default_factory=lambda: ["slic", "felzenszwalb", "planes"])
    occlusion: List[str] = field(default_factory=lambda: ["depth", "zbuffer", "none"])
    potts: List[float] = field(default_factory=lambda: [2.5])


@dataclass
class PropagationConfig:
    method: str = "projection"  # propagation method of the default run (projection: paper 1, III-B)
    potts: float = 2.5  # Potts weight b of the pairwise term (paper 1: 2.5)
    occlusion: str = "depth"  # depth: z-buffer + depth-consistency test | zbuffer: nearest point only | none: every projected point votes (the paper)
    depth_tolerance_m: float = 0.05  # depth test: |z_projected - z_measured| allowed, metres ...
    depth_tolerance_rel: float = 0.03  # ... plus this fraction of the measured depth
    accept_missing_depth: bool = True  # depth test: a pixel without a depth measurement accepts the nearest point
    no_evidence: str = "crf"  # pixels whose superpixel got no projected label: crf (the CRF's choice) | unknown (label 0)
    max_cycles: int = 2  # alpha-expansion passes over the labels (each stops early once nothing moves)
    band_px: int = 3  # a pixel may take a label only within this many pixels of a superpixel with evidence for it
    sweep: SweepConfig = field(default_factory=SweepConfig)

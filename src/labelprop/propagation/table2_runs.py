"""Which propagation runs paper 1's Table II reads: each method's variant under a composed config.

The workflow builds its jobs from `default_runs(cfg)` when it plans them; sweeps, robustness
curves, the calibration table, SegNet's Prop training sets, the figures and the review pages all
start from these variants, so they are worked out once, here, from the plain config dict.
"""

from __future__ import annotations

from typing import NamedTuple

from labelprop.propagation.floors import FLOOR_METHODS
from labelprop.propagation.propagate import PROJECTION_METHODS
from labelprop.propagation.variant import optical_flow_variant, projection_variant

# A floor copies a keyframe's annotation: nothing of the config is swept into its folder name.
FLOOR_VARIANT = "annotations"

# Ours, "the" propagated labels every consumer reads (labelprop run/review/export, SegNet's Prop
# sets, calibration, the budget and robustness curves, the sweeps): the refined decode, the best
# non-oracle row of Table II (docs/propagation.md); `projection` stays as its ablation row.
OURS = "projection_refined"

__all__ = ["FLOOR_METHODS", "FLOOR_VARIANT", "OURS", "PROJECTION_METHODS", "Table2Runs", "default_runs"]


class Table2Runs(NamedTuple):
    """`runs`: method -> variant of the runs that sweeps vary and the figures draw (ours under
    OURS, then optical flow); `rows`: Table II's rows in reading order, method -> variant."""

    runs: dict[str, str]
    rows: dict[str, str]


def projection_run(cfg: dict, method: str) -> str:
    """A projection method's variant (labelprop.propagation.propagate): the paper's decode goes
    without the occlusion test, as the paper does; pixel votes use no superpixels and no CRF."""
    superpixels = "none" if method == "projection_votes" else cfg["superpixels"]["method"]
    potts = 0.0 if method == "projection_votes" else cfg["crf"]["potts"]
    occlusion = "none" if method == "projection_paper" else cfg["projection"]["occlusion"]
    return projection_variant(cfg["poses"]["method"], superpixels, potts, occlusion)


def optical_flow_potts(cfg: dict) -> float:
    """The baseline's Potts weight: its own (optical_flow.potts, chosen on the development split),
    or the crf group's where that is null."""
    own = cfg["optical_flow"].get("potts")
    return float(cfg["crf"]["potts"] if own is None else own)


def optical_flow_run(cfg: dict) -> str:
    """The optical-flow baseline's variant (paper 1, IV-A): its flow, superpixels and Potts weight."""
    return optical_flow_variant(cfg["optical_flow"]["flow"], cfg["superpixels"]["method"], optical_flow_potts(cfg))


def oracle_run(cfg: dict) -> str:
    """The superpixel oracle's variant: the superpixels whose majority true class it takes."""
    return f"sp_{cfg['superpixels']['method']}"


def default_runs(cfg: dict) -> Table2Runs:
    """Table II's runs and rows of a composed config (a plain dict). Rows: the floors, the raw
    votes, the baseline, the paper's method as written, the decode without the refined terms (an
    ablation), ours (OURS), ours reading every keyframe that weighs (beyond both papers), and the
    superpixel oracle (a ceiling: it reads the ground truth)."""
    runs = {OURS: projection_run(cfg, OURS), "optical_flow": optical_flow_run(cfg)}
    rows = {
        **{method: FLOOR_VARIANT for method in FLOOR_METHODS},
        "projection_votes": projection_run(cfg, "projection_votes"),
        "optical_flow": runs["optical_flow"],
        "projection_paper": projection_run(cfg, "projection_paper"),
        "projection": projection_run(cfg, "projection"),
        "projection_refined": projection_run(cfg, "projection_refined"),
        "projection_every_keyframe": projection_run(cfg, "projection_every_keyframe"),
        "superpixel_oracle": oracle_run(cfg),
    }
    return Table2Runs(runs, rows)

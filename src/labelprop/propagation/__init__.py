"""Label propagation from annotated keyframes (paper 1, III-B).

Shared parts any method reuses: `keyframes` (which keyframes feed a frame), `votes`
(superpixel scores F from per-pixel votes), `decode` (Potts CRF -> labels + confidence),
`outputs` (the propagated-label folder format), `variant` (output path names).
Methods: `projection` (3D back-projection through camera poses; `run.propagate_projection`) and
the `optical_flow` baseline (flow k -> k-1, eq. 4; `optical_flow_run.propagate_optical_flow`).
"""

from labelprop.io.propagated import PropagatedLabels, PropagationWriter
from labelprop.propagation.decode import decode_labels
from labelprop.propagation.keyframes import propagation_sources
from labelprop.propagation.optical_flow_run import propagate_optical_flow
from labelprop.propagation.propagate import propagate_projection
from labelprop.propagation.variant import (
    optical_flow_variant,
    parse_optical_flow_variant,
    parse_variant,
    projection_variant,
)
from labelprop.propagation.votes import average_scores, superpixel_fractions

__all__ = [
    "PropagatedLabels",
    "PropagationWriter",
    "average_scores",
    "decode_labels",
    "optical_flow_variant",
    "parse_optical_flow_variant",
    "parse_variant",
    "projection_variant",
    "propagate_optical_flow",
    "propagate_projection",
    "propagation_sources",
    "superpixel_fractions",
]

"""The propagation methods whose confidence is calibrated, as holdout runners (labelprop.calibration.holdout).

Table II's floors and projection methods label a single frame from its two nearest keyframes
at the cost of that frame alone, so holding out a keyframe costs one frame per method. The
optical-flow baseline is left out: its label of a keyframe passes along the flow through every
frame from the neighbouring keyframe, the cost of its whole run again for each keyframe. The
superpixel oracle reads the ground truth; it has nothing to calibrate.
"""

from __future__ import annotations

from labelprop.calibration.holdout import Runner
from labelprop.io import FrameStore
from labelprop.propagation.config_groups import PropagationSettings
from labelprop.propagation.floors import FLOOR_METHODS, propagate_floor
from labelprop.propagation.propagate import PROJECTION_METHODS, propagate_projection

CALIBRATED_METHODS = (*FLOOR_METHODS, *PROJECTION_METHODS)


def method_runner(
    method: str, store: FrameStore, poses, superpixels, settings: PropagationSettings | None, palette
) -> Runner:
    """run(propagate, targets, out_dir) for `method` with the settings and inputs of its Table II run
    (superpixels: None for projection_votes and the floors, which use none; settings: None for the
    floors, which read no config group)."""
    if method in FLOOR_METHODS:
        return lambda propagate, targets, out: propagate_floor(
            store, propagate, method, palette, out, targets, progress=False
        )
    if method in PROJECTION_METHODS:
        return lambda propagate, targets, out: propagate_projection(
            store, propagate, poses, superpixels, settings, palette, out, progress=False, targets=targets, method=method
        )
    raise ValueError(f"confidence calibration covers {', '.join(CALIBRATED_METHODS)}; not {method!r}")

"""The config groups a propagation method reads, handed to it as one frozen value.

Each method declares its groups once (GROUPS_READ); the workflow's rules pass exactly those
groups, whole, so editing a key reruns the methods that read its group and no other, and the
library sees a group it was not passed as None rather than a silent default.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Mapping

from labelprop.config.propagation import (
    CrfConfig,
    EveryKeyframeConfig,
    EvidenceConfig,
    OpticalFlowConfig,
    ProjectionConfig,
    RefinedConfig,
)
from labelprop.config.structured import structured

GROUPS_READ = {
    "projection": ("crf", "projection", "evidence"),
    "projection_paper": ("crf", "projection", "evidence"),  # the paper's decode reads crf.potts only
    "projection_votes": ("projection", "evidence"),  # no CRF: each pixel keeps its own votes
    "projection_refined": ("crf", "projection", "projection_refined", "evidence"),
    "projection_every_keyframe": ("crf", "projection", "projection_refined", "every_keyframe", "evidence"),
    "optical_flow": ("crf", "optical_flow", "evidence"),
}
"""method -> the config groups its labels depend on."""

SCHEMAS = {
    "crf": CrfConfig,
    "projection": ProjectionConfig,
    "projection_refined": RefinedConfig,
    "every_keyframe": EveryKeyframeConfig,
    "optical_flow": OpticalFlowConfig,
    "evidence": EvidenceConfig,
}

VARIANT_KEYS = {"potts": "crf", "occlusion": "projection", "flow": "optical_flow"}
"""Keys a variant name carries (labelprop.propagation.variant) -> the group each overrides."""


@dataclass(frozen=True)
class PropagationSettings:
    """One run's settings: the groups its method reads; the others are None."""

    crf: CrfConfig | None = None
    projection: ProjectionConfig | None = None
    projection_refined: RefinedConfig | None = None
    every_keyframe: EveryKeyframeConfig | None = None
    optical_flow: OpticalFlowConfig | None = None
    evidence: EvidenceConfig | None = None

    @classmethod
    def from_groups(cls, groups: Mapping[str, Mapping]) -> "PropagationSettings":
        """From the composed config's plain group dicts (a rule's params)."""
        unknown = sorted(set(groups) - set(SCHEMAS))
        if unknown:
            raise ValueError(f"propagation settings take the groups {sorted(SCHEMAS)}, not {unknown}")
        return cls(**{name: structured(SCHEMAS[name], value, name) for name, value in groups.items()})

    def groups(self) -> dict:
        """The groups present as plain dicts (what a propagated folder's manifest records)."""
        return {name: asdict(getattr(self, name)) for name in SCHEMAS if getattr(self, name) is not None}


# Keys that only decide a run's variant when the jobs are planned (the variant then sets the value
# the job reads): optical flow's own Potts weight becomes its variant's potts, hence crf.potts.
PLANNING_ONLY = (("optical_flow", "potts"),)


def method_groups(config: Mapping, method: str, swept: Mapping | None = None) -> dict:
    """{group: plain dict} of what `method` reads in the composed `config`, with the values a
    variant name carries (`swept`: potts, occlusion, flow) written into their groups."""
    if method not in GROUPS_READ:
        raise ValueError(f"propagation method must be one of {tuple(GROUPS_READ)}, found {method!r}")
    groups = {name: dict(config[name]) for name in GROUPS_READ[method]}
    for group, key in PLANNING_ONLY:  # in the variant already: a job that reads it twice could disagree
        groups.get(group, {}).pop(key, None)
    for key, value in (swept or {}).items():
        group = VARIANT_KEYS.get(key)
        if group in groups:
            groups[group][key] = value
    return groups


def method_settings(config: Mapping, method: str, swept: Mapping | None = None) -> PropagationSettings:
    """`method_groups` as the frozen value the library takes."""
    return PropagationSettings.from_groups(method_groups(config, method, swept))

"""Variant names: the swept parameters of a propagation run, spelled into its output path.

    poses_<method>-sp_<superpixels>-potts<b>-occ_<occlusion>     e.g. poses_gt-sp_planes-potts2.5-occ_depth

Any method's variant may end in `-kf<ratio>`: the run propagates from the keyframe split of that
ratio (split/<ratio>.json) instead of split.ratio's (keyframe-ratio sweeps). `with_potts` and
`with_keyframe_ratio` rewrite one swept value of any method's variant, so sweeps are generic.

Everything else a run uses is in the rule's params, so editing it reruns the same variant.
"""

from __future__ import annotations

import re

PATTERN = re.compile(r"^poses_(?P<poses>[A-Za-z0-9_]+)-sp_(?P<superpixels>[A-Za-z0-9_]+)-potts(?P<potts>[0-9.]+)-occ_(?P<occlusion>[a-z]+)$")


def projection_variant(poses: str, superpixels: str, potts: float, occlusion: str) -> str:
    return f"poses_{poses}-sp_{superpixels}-potts{potts:g}-occ_{occlusion}"


def parse_variant(variant: str) -> dict:
    """The swept values of a variant name; ValueError if it does not follow the scheme."""
    match = PATTERN.match(split_keyframe_ratio(variant)[0])
    if not match:
        raise ValueError(f"variant {variant!r} does not read poses_<m>-sp_<m>-potts<b>-occ_<mode>")
    values = match.groupdict()
    values["potts"] = float(values["potts"])
    return values


FLOW_PATTERN = re.compile(r"^flow_(?P<flow>[a-z]+)-sp_(?P<superpixels>[A-Za-z0-9_]+)-potts(?P<potts>[0-9.]+)$")


def optical_flow_variant(flow: str, superpixels: str, potts: float) -> str:
    """Optical-flow baseline runs: flow_<dis|farneback>-sp_<superpixels>-potts<b>."""
    return f"flow_{flow}-sp_{superpixels}-potts{potts:g}"


def parse_optical_flow_variant(variant: str) -> dict:
    match = FLOW_PATTERN.match(split_keyframe_ratio(variant)[0])
    if not match:
        raise ValueError(f"variant {variant!r} does not read flow_<method>-sp_<m>-potts<b>")
    values = match.groupdict()
    values["potts"] = float(values["potts"])
    return values


RATIO_SUFFIX = re.compile(r"^(?P<base>.+)-kf(?P<ratio>[0-9]*\.?[0-9]+)$")
POTTS_FIELD = re.compile(r"-potts[0-9.]+(?=-|$)")


def split_keyframe_ratio(variant: str) -> tuple[str, float | None]:
    """(variant without its -kf<ratio> suffix, the ratio or None when the run uses split.ratio)."""
    match = RATIO_SUFFIX.match(variant)
    return (match.group("base"), float(match.group("ratio"))) if match else (variant, None)


def with_keyframe_ratio(variant: str, ratio: float | None) -> str:
    """The variant propagating from the keyframe split of `ratio` (None: split.ratio's, no suffix)."""
    base, _ = split_keyframe_ratio(variant)
    if ratio is None:
        return base
    if not 0.0 < ratio < 1.0:
        raise ValueError(f"keyframe ratio must lie strictly between 0 and 1, found {ratio}")
    return f"{base}-kf{ratio:g}"


def with_potts(variant: str, potts: float) -> str:
    """The variant with Potts weight b = `potts` (every method's scheme has a -potts<b> field)."""
    if not POTTS_FIELD.search(variant):
        raise ValueError(f"variant {variant!r} has no -potts<b> field to sweep")
    return POTTS_FIELD.sub(f"-potts{potts:g}", variant, count=1)

"""Variant names: the swept parameters of a propagation run, spelled into its output path.

    poses_<method>-sp_<superpixels>-potts<b>-occ_<occlusion>     e.g. poses_gt-sp_planes-potts2.5-occ_depth

Everything else a run uses is in the rule's params, so editing it reruns the same variant.
"""

from __future__ import annotations

import re

PATTERN = re.compile(r"^poses_(?P<poses>[A-Za-z0-9_]+)-sp_(?P<superpixels>[A-Za-z0-9_]+)-potts(?P<potts>[0-9.]+)-occ_(?P<occlusion>[a-z]+)$")


def projection_variant(poses: str, superpixels: str, potts: float, occlusion: str) -> str:
    return f"poses_{poses}-sp_{superpixels}-potts{potts:g}-occ_{occlusion}"


def parse_variant(variant: str) -> dict:
    """The swept values of a variant name; ValueError if it does not follow the scheme."""
    match = PATTERN.match(variant)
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
    match = FLOW_PATTERN.match(variant)
    if not match:
        raise ValueError(f"variant {variant!r} does not read flow_<method>-sp_<m>-potts<b>")
    values = match.groupdict()
    values["potts"] = float(values["potts"])
    return values

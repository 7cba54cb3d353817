"""Variant names: the swept parameters of a propagation run, spelled into its output path.

    poses_<method>-sp_<superpixels>-potts<b>-occ_<occlusion>     e.g. poses_gt-sp_planes-potts2.5-occ_depth

A projection variant may go on with perturbations of what the run reads (robustness curves,
labelprop.propagation.perturb), in this order, each left out when it is zero:

    -noise<t>cm<r>deg   every camera pose moved t cm and turned r degrees   -noise2cm0deg
    -shift<px>px        every depth map shifted px pixels to the right      -shift4px

so the unperturbed run keeps the name (and the cached folder) it always had. Any method's variant
may end in `-kf<ratio>`: the run propagates from the keyframe split of that ratio
(split/<ratio>.json) instead of split.ratio's (keyframe-ratio sweeps). `with_potts`,
`with_keyframe_ratio`, `with_pose_noise` and `with_depth_shift` rewrite one value of a variant,
so sweeps are generic.

Everything else a run uses is in the rule's params, so editing it reruns the same variant.
"""

from __future__ import annotations

import math
import re

PATTERN = re.compile(
    r"^poses_(?P<poses>[A-Za-z0-9_]+)-sp_(?P<superpixels>[A-Za-z0-9_]+)-potts(?P<potts>[0-9.]+)-occ_(?P<occlusion>[a-z]+)"
    r"(?:-noise(?P<translation_cm>[0-9.]+)cm(?P<rotation_deg>[0-9.]+)deg)?(?:-shift(?P<shift_px>[0-9]+)px)?$"
)
# the perturbation fields and their values when a name leaves them out
PERTURBATION_DEFAULTS = {"translation_cm": 0.0, "rotation_deg": 0.0, "shift_px": 0}


class ProjectionFields(dict):
    """The values a projection variant names. Perturbations it leaves out are not stored but read
    as their defaults (no pose noise, no depth shift), so an unperturbed name parses to the very
    dict it always did while `fields["shift_px"]` still answers 0."""

    def __missing__(self, key):
        if key in PERTURBATION_DEFAULTS:
            return PERTURBATION_DEFAULTS[key]
        raise KeyError(key)

    def get(self, key, default=None):
        return self[key] if key in self or key in PERTURBATION_DEFAULTS else default


def projection_variant(poses: str, superpixels: str, potts: float, occlusion: str) -> str:
    return f"poses_{poses}-sp_{superpixels}-potts{potts:g}-occ_{occlusion}"


def parse_variant(variant: str) -> ProjectionFields:
    """The swept values of a variant name; ValueError if it does not follow the scheme."""
    match = PATTERN.match(split_keyframe_ratio(variant)[0])
    if not match:
        raise ValueError(
            f"variant {variant!r} does not read poses_<m>-sp_<m>-potts<b>-occ_<mode>[-noise<t>cm<r>deg][-shift<px>px]"
        )
    values = ProjectionFields((k, v) for k, v in match.groupdict().items() if v is not None)
    values["potts"] = float(values["potts"])
    for key in ("translation_cm", "rotation_deg"):
        if key in values:
            values[key] = float(values[key])
    if "shift_px" in values:
        values["shift_px"] = int(values["shift_px"])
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


def with_pose_noise(variant: str, translation_cm: float, rotation_deg: float) -> str:
    """The projection variant whose camera poses get `translation_cm` / `rotation_deg` of noise
    (both 0: the unperturbed variant); its depth shift and keyframe ratio are kept."""
    for name, value in (("translation", translation_cm), ("rotation", rotation_deg)):
        if not (math.isfinite(value) and value >= 0):
            raise ValueError(f"pose noise {name} must be a finite magnitude >= 0, found {value}")
    return _rewritten(variant, translation_cm=float(translation_cm), rotation_deg=float(rotation_deg))


def with_depth_shift(variant: str, shift_px: int) -> str:
    """The projection variant whose depth maps are shifted `shift_px` whole pixels to the right of
    colour (0: the unperturbed variant); its pose noise and keyframe ratio are kept."""
    if int(shift_px) != shift_px or shift_px < 0:
        raise ValueError(f"depth shift must be a whole number of pixels >= 0, found {shift_px}")
    return _rewritten(variant, shift_px=int(shift_px))


def _rewritten(variant: str, **changes) -> str:
    base, ratio = split_keyframe_ratio(variant)
    fields = parse_variant(base)  # ValueError for another method's scheme (optical flow reads neither poses nor depth)
    fields.update(changes)
    name = projection_variant(fields["poses"], fields["superpixels"], fields["potts"], fields["occlusion"])
    if fields["translation_cm"] or fields["rotation_deg"]:
        name += f"-noise{fields['translation_cm']:g}cm{fields['rotation_deg']:g}deg"
    if fields["shift_px"]:
        name += f"-shift{fields['shift_px']}px"
    if not PATTERN.match(name):  # e.g. 1e-05 cm: the name would not parse back
        raise ValueError(f"{changes} cannot be spelled into a variant name ({name!r}); give plain decimals")
    return with_keyframe_ratio(name, ratio)

"""Variant names: the swept parameters of a propagation run, spelled into its output path.

One scheme per method, each a sequence of tokens joined by `-`:

    projection     poses_<poses>-sp_<superpixels>-potts<potts>-occ_<occlusion>     poses_gt-sp_planes-potts2.5-occ_depth
    optical_flow   flow_<flow>-sp_<superpixels>-potts<potts>                        flow_dis-sp_planes-potts2.5

A projection variant may go on with perturbations of what the run reads (robustness curves,
labelprop.propagation.perturb), in this order, each left out when it is zero:

    -noise<t>cm<r>deg   every camera pose moved t cm and turned r degrees   -noise2cm0deg
    -shift<px>px        every depth map shifted px pixels to the right      -shift4px

so the unperturbed run keeps the name (and the cached folder) it always had. Any method's variant
may end in `-kf<ratio>`: the run propagates from the keyframe split of that split ratio
(split/<ratio>.json) instead of split.ratio's (split-ratio sweeps and curves). `variant_name`
spells and `parse` reads every scheme; `rewritten` changes some values of any variant and keeps
the rest, which is all a sweep or a robustness axis does (`with_potts`, `with_pose_noise`, ...).

A float is written as `{:g}` writes it where that is a plain decimal reading back as the same
float (every value a config has held so far: `2.5`, `0`, `0.375`); any other finite float gets
its shortest exact form with `m` for the minus sign, since `-` separates tokens (`1em5` is
1e-05, `m1` is -1, `1000000000` is 1e9), so every float has one name and reads back unchanged.

Everything else a run uses is in the rule's params, so editing it reruns the same variant.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

FLOAT_PATTERN = r"m?[0-9]+(?:\.[0-9]+)?(?:em?[0-9]+)?"
VALUE_PATTERNS = {str: r"[A-Za-z0-9_]+", float: FLOAT_PATTERN, int: r"[0-9]+"}
PLAIN_DECIMAL = re.compile(r"[0-9]+(?:\.[0-9]+)?")


def spell_float(value: float) -> str:
    """`value` as a variant name writes it (see the module docstring); ValueError if not finite."""
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"a variant name holds finite numbers only, found {value}")
    if value == 0:
        return "0"  # -0.0 too: one run
    short = f"{value:g}"
    if PLAIN_DECIMAL.fullmatch(short) and float(short) == value:
        return short
    mantissa, _, exponent = repr(value).partition("e")
    mantissa = mantissa.removesuffix(".0")
    exponent = f"e{int(exponent)}" if exponent else ""
    return (mantissa + exponent).replace("-", "m")


def read_float(text: str) -> float:
    """The float `spell_float` wrote as `text`; ValueError if `text` is not such a spelling."""
    if not re.fullmatch(FLOAT_PATTERN, text):
        raise ValueError(f"{text!r} is not a number as variant names write them (e.g. 2.5, m1, 1em5)")
    return float(text.replace("m", "-"))


READERS = {str: str, float: read_float, int: int}


@dataclass(frozen=True)
class Token:
    """One `-`-separated part of a name: a template such as `noise{translation_cm}cm{rotation_deg}deg`
    with a type per value; an optional token is left out when its values equal their defaults."""

    template: str
    types: dict
    defaults: dict = field(default_factory=dict)

    @property
    def optional(self) -> bool:
        return bool(self.defaults)

    def regex(self) -> str:
        return re.sub(
            r"\{(\w+)\}", lambda m: f"(?P<{m.group(1)}>{VALUE_PATTERNS[self.types[m.group(1)]]})", self.template
        )

    def spell(self, values: dict) -> str:
        def value(name):
            v = values[name]
            return spell_float(v) if self.types[name] is float else str(v)

        return re.sub(r"\{(\w+)\}", lambda m: value(m.group(1)), self.template)

    def usage(self) -> str:
        return re.sub(r"\{(\w+)\}", lambda m: f"<{m.group(1)}>", self.template)


SCHEMES = {
    "projection": (
        Token("poses_{poses}", {"poses": str}),
        Token("sp_{superpixels}", {"superpixels": str}),
        Token("potts{potts}", {"potts": float}),
        Token("occ_{occlusion}", {"occlusion": str}),
        Token(
            "noise{translation_cm}cm{rotation_deg}deg",
            {"translation_cm": float, "rotation_deg": float},
            {"translation_cm": 0.0, "rotation_deg": 0.0},
        ),
        Token("shift{shift_px}px", {"shift_px": int}, {"shift_px": 0}),
    ),
    "optical_flow": (
        Token("flow_{flow}", {"flow": str}),
        Token("sp_{superpixels}", {"superpixels": str}),
        Token("potts{potts}", {"potts": float}),
    ),
}


class VariantFields(dict):
    """The values a variant names. Optional values it leaves out are not stored but read as their
    defaults (no pose noise, no depth shift), so an unperturbed name parses to the very dict it
    always did while `fields["shift_px"]` still answers 0."""

    defaults: dict = {}

    def __missing__(self, key):
        if key in self.defaults:
            return self.defaults[key]
        raise KeyError(key)

    def get(self, key, default=None):
        return self[key] if key in self or key in self.defaults else default


def _joined(method: str, part, optional: str) -> str:
    """The scheme's tokens, each as `part(token)`, joined by `-`; an optional one wrapped in
    `optional` (which brings its own `-`)."""
    return "".join(
        optional.format(part(t)) if t.optional else ("-" if k else "") + part(t) for k, t in enumerate(SCHEMES[method])
    )


PATTERNS = {method: re.compile("^" + _joined(method, Token.regex, "(?:-{})?") + "$") for method in SCHEMES}
TYPES = {method: {k: t for token in tokens for k, t in token.types.items()} for method, tokens in SCHEMES.items()}
DEFAULTS = {method: {k: d for token in tokens for k, d in token.defaults.items()} for method, tokens in SCHEMES.items()}


def usage(method: str) -> str:
    return _joined(method, Token.usage, "[-{}]")


def variant_name(method: str, values: dict) -> str:
    """The name of `method`'s run with these values (optional tokens at their defaults left out)."""
    parts = []
    for token in SCHEMES[method]:
        if token.optional and all(values.get(k, d) == d for k, d in token.defaults.items()):
            continue
        parts.append(token.spell({**token.defaults, **values}))
    return "-".join(parts)


def parse(method: str, variant: str) -> VariantFields:
    """The values a `method` variant names (its -kf<ratio> suffix aside); ValueError if it does not
    follow the scheme."""
    match = PATTERNS[method].match(split_ratio_suffix(variant)[0])
    if not match:
        raise ValueError(f"variant {variant!r} does not read {usage(method)}")
    values = VariantFields((k, READERS[TYPES[method][k]](v)) for k, v in match.groupdict().items() if v is not None)
    values.defaults = DEFAULTS[method]
    return values


def method_of(variant: str) -> str:
    """The method whose scheme the variant follows."""
    base = split_ratio_suffix(variant)[0]
    for method, pattern in PATTERNS.items():
        if pattern.match(base):
            return method
    raise ValueError(f"variant {variant!r} follows no scheme: " + "; ".join(f"{m}: {usage(m)}" for m in SCHEMES))


def rewritten(variant: str, **changes) -> str:
    """The variant with `changes` written into its values (its split ratio kept); ValueError
    when its method's scheme has no such value, or the new name would not parse back."""
    base, ratio = split_ratio_suffix(variant)
    method = method_of(base)
    fields = parse(method, base)
    unknown = sorted(set(changes) - set(TYPES[method]))
    if unknown:
        raise ValueError(f"variant {variant!r} ({method}) has no {', '.join(unknown)} to change")
    name = variant_name(method, {**fields, **changes})
    try:
        parsed = parse(method, name)
    except ValueError:
        parsed = None
    if parsed is None or any(parsed[k] != v for k, v in changes.items()):  # e.g. a string with a '-'
        raise ValueError(f"{changes} cannot be spelled into a variant name ({name!r})")
    return with_split_ratio_suffix(name, ratio)


def projection_variant(poses: str, superpixels: str, potts: float, occlusion: str) -> str:
    return variant_name(
        "projection", {"poses": poses, "superpixels": superpixels, "potts": potts, "occlusion": occlusion}
    )


def parse_variant(variant: str) -> VariantFields:
    """The values of a projection variant."""
    return parse("projection", variant)


def optical_flow_variant(flow: str, superpixels: str, potts: float) -> str:
    """Optical-flow baseline runs: flow_<dis|farneback>-sp_<superpixels>-potts<b>."""
    return variant_name("optical_flow", {"flow": flow, "superpixels": superpixels, "potts": potts})


def parse_optical_flow_variant(variant: str) -> VariantFields:
    return parse("optical_flow", variant)


RATIO_SUFFIX = re.compile(rf"^(?P<base>.+)-kf(?P<ratio>{FLOAT_PATTERN})$")


def split_ratio_suffix(variant: str) -> tuple[str, float | None]:
    """(variant without its -kf<ratio> suffix, that split ratio or None when the run uses split.ratio)."""
    match = RATIO_SUFFIX.match(variant)
    return (match.group("base"), read_float(match.group("ratio"))) if match else (variant, None)


def with_split_ratio_suffix(variant: str, ratio: float | None) -> str:
    """The variant propagating from the keyframe split of `ratio` (None: split.ratio's, no suffix)."""
    base, _ = split_ratio_suffix(variant)
    if ratio is None:
        return base
    if not 0.0 < ratio < 1.0:
        raise ValueError(f"a split ratio must lie strictly between 0 and 1, found {ratio}")
    return f"{base}-kf{spell_float(ratio)}"


def with_split_ratio(variant: str, ratio: float, split_ratio: float | None) -> str:
    """The variant propagating from the split of `ratio`; at `split_ratio` (split.ratio) that is
    the default run itself, without a -kf suffix, so sweeps and curves reuse it."""
    same = split_ratio is not None and abs(ratio - split_ratio) < 1e-12
    return with_split_ratio_suffix(variant, None if same else float(ratio))


def with_potts(variant: str, potts: float) -> str:
    """The variant with Potts weight b = `potts` (every method's scheme has a potts value)."""
    return rewritten(variant, potts=float(potts))


def with_pose_noise(variant: str, translation_cm: float, rotation_deg: float) -> str:
    """The projection variant whose camera poses get `translation_cm` / `rotation_deg` of noise
    (both 0: the unperturbed variant); its depth shift and split ratio are kept."""
    for name, value in (("translation", translation_cm), ("rotation", rotation_deg)):
        if not (math.isfinite(value) and value >= 0):
            raise ValueError(f"pose noise {name} must be a finite magnitude >= 0, found {value}")
    return rewritten(variant, translation_cm=float(translation_cm), rotation_deg=float(rotation_deg))


def with_depth_shift(variant: str, shift_px: int) -> str:
    """The projection variant whose depth maps are shifted `shift_px` whole pixels to the right of
    colour (0: the unperturbed variant); its pose noise and split ratio are kept."""
    if int(shift_px) != shift_px or shift_px < 0:
        raise ValueError(f"depth shift must be a whole number of pixels >= 0, found {shift_px}")
    return rewritten(variant, shift_px=int(shift_px))

"""One variant scheme for every propagation method: names round-trip, values rewrite in place."""

from __future__ import annotations

import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from labelprop.propagation.variant import (
    SCHEMES,
    method_of,
    parse,
    read_float,
    rewritten,
    spell_float,
    split_ratio_suffix,
    variant_name,
    with_potts,
    with_split_ratio,
    with_split_ratio_suffix,
)

VALUES = {
    "projection": {
        "poses": "odometry",
        "superpixels": "planes",
        "potts": 2.5,
        "occlusion": "depth",
        "translation_cm": 2.0,
        "rotation_deg": 0.5,
        "shift_px": 4,
    },
    "optical_flow": {"flow": "farneback", "superpixels": "slic", "potts": 0.0},
}


@pytest.mark.parametrize("method", sorted(SCHEMES))
def test_every_scheme_spells_and_parses_back(method):
    name = variant_name(method, VALUES[method])
    assert method_of(name) == method and dict(parse(method, name)) == VALUES[method]
    assert parse(method, with_split_ratio_suffix(name, 0.5)) == parse(method, name)


def test_optional_tokens_are_left_out_at_their_defaults_and_read_back_as_them():
    plain = {k: VALUES["projection"][k] for k in ("poses", "superpixels", "potts", "occlusion")}
    name = variant_name("projection", {**plain, "translation_cm": 0.0, "rotation_deg": 0.0, "shift_px": 0})
    assert name == "poses_odometry-sp_planes-potts2.5-occ_depth"
    fields = parse("projection", name)
    assert dict(fields) == plain and fields["shift_px"] == 0 and fields.get("rotation_deg") == 0.0


def test_rewriting_changes_only_the_named_values_of_any_method():
    flow = variant_name("optical_flow", VALUES["optical_flow"]) + "-kf0.25"
    assert with_potts(flow, 5) == "flow_farneback-sp_slic-potts5-kf0.25"
    projection = variant_name("projection", VALUES["projection"])
    assert rewritten(projection, shift_px=0) == "poses_odometry-sp_planes-potts2.5-occ_depth-noise2cm0.5deg"
    with pytest.raises(ValueError, match="has no shift_px"):
        rewritten(flow, shift_px=2)
    with pytest.raises(ValueError, match="follows no scheme"):
        method_of("potts2.5")


def test_the_split_ratio_itself_is_the_default_run():
    base = variant_name("optical_flow", VALUES["optical_flow"])
    assert with_split_ratio(base, 0.75, 0.75) == base
    assert with_split_ratio(base, 0.5, 0.75) == base + "-kf0.5" == with_split_ratio(base, 0.5, None)


# Every value a config or sweep list holds today: their names (and cached folders) must not move.
VALUES_IN_USE = [0.0, 0.25, 0.375, 0.5, 0.625, 0.75, 1.0, 2.0, 2.5, 5.0, 10.0, 1, 4, 8]


@pytest.mark.parametrize("value", VALUES_IN_USE)
def test_the_values_in_use_keep_the_names_they_always_had(value):
    assert spell_float(value) == f"{value:g}"


def test_existing_variant_names_are_unchanged():
    assert variant_name("projection", {**VALUES["projection"], "translation_cm": 0.0, "rotation_deg": 0.0}) == (
        "poses_odometry-sp_planes-potts2.5-occ_depth-shift4px"
    )
    assert variant_name("optical_flow", VALUES["optical_flow"]) == "flow_farneback-sp_slic-potts0"
    assert with_split_ratio("flow_dis-sp_planes-potts2.5", 0.375, 0.75) == "flow_dis-sp_planes-potts2.5-kf0.375"


@pytest.mark.parametrize(
    "value, spelled", [(1e-5, "1em5"), (-1.0, "m1"), (1e9, "1000000000"), (-2.5e-300, "m2.5em300"), (1e300, "1e300")]
)
def test_tiny_huge_and_negative_values_get_names_without_the_separator(value, spelled):
    assert spell_float(value) == spelled and read_float(spelled) == value
    name = with_potts("poses_gt-sp_planes-potts2.5-occ_depth", value)
    assert name == f"poses_gt-sp_planes-potts{spelled}-occ_depth" and parse("projection", name)["potts"] == value


def test_a_value_without_a_finite_spelling_is_refused():
    for value in (float("nan"), float("inf"), -float("inf")):
        with pytest.raises(ValueError, match="finite"):
            spell_float(value)
    with pytest.raises(ValueError, match="not a number"):
        read_float("1e-05")


FINITE = st.floats(allow_nan=False, allow_infinity=False)


@given(FINITE)
@example(-0.0)
@example(5e-324)
@example(-1.7976931348623157e308)
@example(0.1 + 0.2)
def test_every_finite_float_reads_back_from_its_name(value):
    spelled = spell_float(value)
    assert "-" not in spelled and read_float(spelled) == value


@given(potts=FINITE, translation=FINITE, rotation=FINITE)
def test_every_value_of_every_scheme_round_trips_without_colliding_with_the_next_token(potts, translation, rotation):
    values = {**VALUES["projection"], "potts": potts, "translation_cm": translation, "rotation_deg": rotation}
    name = variant_name("projection", values)
    assert method_of(name) == "projection"
    parsed = parse("projection", name)
    assert (parsed["potts"], parsed["translation_cm"], parsed["rotation_deg"]) == (potts, translation, rotation)
    flow = variant_name("optical_flow", {**VALUES["optical_flow"], "potts": potts})
    assert method_of(flow) == "optical_flow" and parse("optical_flow", flow)["potts"] == potts


@given(st.floats(min_value=0.0, max_value=1.0, exclude_min=True, exclude_max=True))
def test_every_split_ratio_round_trips_through_the_kf_suffix(ratio):
    name = with_split_ratio_suffix("poses_gt-sp_planes-potts2.5-occ_depth-shift4px", ratio)
    assert split_ratio_suffix(name) == ("poses_gt-sp_planes-potts2.5-occ_depth-shift4px", ratio)
    assert parse("projection", name)["shift_px"] == 4

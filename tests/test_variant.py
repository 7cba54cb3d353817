"""One variant scheme for every propagation method: names round-trip, values rewrite in place."""

from __future__ import annotations

import pytest

from labelprop.propagation.variant import (
    SCHEMES,
    method_of,
    parse,
    rewritten,
    variant_name,
    with_keyframe_ratio,
    with_potts,
    with_split_ratio,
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
    assert parse(method, with_keyframe_ratio(name, 0.5)) == parse(method, name)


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

"""A video's own confidence calibration (labelprop.calibration.sequence_fit): fitted on its
held-out keyframes, its error measured leave one keyframe out, its file, and the review page
that shows the confidence through it with a colour scale and says how well it fits."""

from __future__ import annotations

import json

import numpy as np
import pytest

from labelprop.calibration.ece import RAW, expected_calibration_error, pooled_calibration_error
from labelprop.calibration.sequence_fit import fit_sequence, read_sequence_calibration, write_sequence_calibration
from labelprop.errors import InputError
from labelprop.viewer.page import calibration_summary, calibration_text
from labelprop.viewer.template import SCALE_STOPS, ramp
from test_calibration import counts_of


def overconfident(right: int, wrong: int) -> np.ndarray:
    """Every pixel at confidence 1 (level 255), `right` of them right."""
    return counts_of({255: (wrong, right)})


def test_an_overconfident_video_is_mapped_to_its_accuracy_and_checked_on_unseen_keyframes():
    per_keyframe = {
        "000010": overconfident(600, 400),
        "000040": overconfident(300, 200),
        "000070": overconfident(60, 40),
    }
    calibration = fit_sequence(per_keyframe, "projection_refined", "v")
    assert calibration.fitted and calibration.keyframes == ["000010", "000040", "000070"]
    assert calibration.pixels == 1600 and calibration.accuracy == pytest.approx(0.6)
    assert calibration.ece_raw == pytest.approx(0.4)  # confidence 1, right 60 %
    assert calibration.map[255] == pytest.approx(0.6)
    assert calibration.ece_calibrated == pytest.approx(0.0, abs=1e-9)  # each fold's map is 0.6 too
    assert calibration.apply(np.array([1.0, 0.0])).tolist() == pytest.approx([0.6, calibration.map[0]])


def test_leave_one_out_error_is_that_of_maps_that_never_saw_the_keyframe():
    """Two keyframes that disagree: each one's map is fitted on the other, so the held-out error is
    the gap between them, though the map fitted on both fits neither badly."""
    per_keyframe = {"a": overconfident(900, 100), "b": overconfident(100, 900)}
    calibration = fit_sequence(per_keyframe, "m", "v")
    assert calibration.map[255] == pytest.approx(0.5)
    assert calibration.ece_calibrated == pytest.approx(0.8)  # a scored by b's 0.1, b by a's 0.9
    assert calibration.ece_raw == pytest.approx(0.5)


def test_pooled_error_of_one_fold_is_the_plain_error():
    counts = counts_of({10: (5, 1), 128: (3, 3), 250: (1, 9)})
    assert pooled_calibration_error([(counts, RAW)]) == expected_calibration_error(counts)
    assert np.isnan(pooled_calibration_error([]))


def test_one_keyframe_is_not_enough_and_the_page_says_raw(tmp_path):
    calibration = fit_sequence({"000010": overconfident(6, 4)}, "m", "v")
    assert not calibration.fitted and calibration.ece_calibrated is None and calibration.map == RAW.round(6).tolist()
    text = calibration_text(calibration_summary(calibration))
    assert text.startswith("Raw confidence") and "1 held-out keyframe(s)" in text
    assert calibration_text(calibration_summary(None)).endswith("no calibration was run.")


def test_the_file_round_trips_and_a_broken_one_is_named(tmp_path):
    calibration = fit_sequence({"a": overconfident(6, 4), "b": overconfident(7, 3)}, "m", "v")
    write_sequence_calibration(tmp_path / "c.json", calibration)
    assert read_sequence_calibration(tmp_path / "c.json") == calibration
    body = json.loads((tmp_path / "c.json").read_text())
    (tmp_path / "short.json").write_text(json.dumps({**body, "map": body["map"][:10]}))
    with pytest.raises(InputError, match="short.json.*256 values"):
        read_sequence_calibration(tmp_path / "short.json")
    (tmp_path / "odd.json").write_text('{"method": "m"}')
    with pytest.raises(InputError, match="not a sequence calibration file"):
        read_sequence_calibration(tmp_path / "odd.json")


def test_the_page_sentence_states_the_held_out_error():
    calibration = fit_sequence({"a": overconfident(900, 100), "b": overconfident(100, 900)}, "m", "v")
    text = calibration_text(calibration_summary(calibration))
    assert "own 2 annotated keyframes" in text and "2,000 pixels, 50.0 % of them right" in text
    assert "leave one keyframe out): 80.0 %, against 50.0 % for the raw confidence" in text


def test_the_colour_scale_runs_red_through_yellow_to_green():
    colours = ramp()
    assert len(colours) == 256 and colours[0] == list(SCALE_STOPS[0][1]) and colours[-1] == list(SCALE_STOPS[-1][1])
    red, green = np.array(colours)[:, 0], np.array(colours)[:, 1]
    assert red[0] > green[0] and green[-1] > red[-1] and colours[128][0] > 200 and colours[128][1] > 200  # yellow


def test_a_video_holds_out_every_keyframe_until_it_has_two_interior_ones():
    from labelprop.calibration.holdout import holdout_keyframes

    assert holdout_keyframes(["a", "b", "c"], interior_at_least=2) == ["a", "b", "c"]  # one interior: all
    assert holdout_keyframes(["a", "b", "c", "d"], interior_at_least=2) == ["b", "c"]
    assert holdout_keyframes(["a", "b", "c"]) == ["b"]  # the tables' rule is unchanged
    assert holdout_keyframes(["a"], interior_at_least=2) == []

"""Holm's correction, the smallest detectable gain and the family columns every table of claims adds."""

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from labelprop.evaluation.family import FAMILY_PREFIX, family_columns, family_sentence
from labelprop.evaluation.multiple_testing import holm, holm_by_hypothesis
from labelprop.evaluation.power import (
    RULED_OUT,
    TOO_SMALL,
    detectable_gain_normal,
    detectable_gain_t,
    family_interval,
    t_power,
    with_power,
)


def test_holm_on_a_hand_worked_family():
    # sorted 0.005, 0.01, 0.03, 0.04 times 4, 3, 2, 1 = 0.02, 0.03, 0.06, 0.04; made non-decreasing: 0.06 last
    assert holm([0.01, 0.04, 0.03, 0.005]) == pytest.approx([0.03, 0.06, 0.06, 0.02])
    # Holm rejects all three at 0.05 where Bonferroni (0.03, 0.06, 0.075) rejects one
    assert holm([0.01, 0.02, 0.025]) == pytest.approx([0.03, 0.04, 0.04])
    assert holm([0.5, 0.9]) == pytest.approx([1.0, 1.0])  # capped at 1
    assert holm([0.03]) == pytest.approx([0.03])  # a family of one: unchanged


def test_holm_degenerate_cases():
    # an untested claim stays NaN but counts in m
    adjusted = holm([0.01, np.nan, 0.02])
    assert np.isnan(adjusted[1]) and adjusted[[0, 2]] == pytest.approx([0.03, 0.04])
    assert np.isnan(holm([np.nan, np.nan])).all() and holm([]).shape == (0,)
    # the same models compared twice are one hypothesis: m = 2, not 3
    adjusted, m = holm_by_hypothesis([0.01, 0.01, 0.02], ["a", "a", "b"])
    assert m == 2 and adjusted == pytest.approx([0.02, 0.02, 0.02])


def test_detectable_gain_of_the_t_test_against_the_noncentral_t_and_the_closed_form():
    """Exact: the noncentral t gives power 0.8 at the answer. Closed form (approximate, ignores the
    far tail and the skew of the noncentral t): (t_{1-alpha/2,n-1} + t_{0.8,n-1}) sd / sqrt(n)."""
    for n, alpha, within in ((5, 0.05, 0.02), (8, 0.05 / 24, 0.06), (30, 0.05, 0.005)):
        gain = detectable_gain_t(2.0, n, alpha)
        assert t_power(gain, 2.0, n, alpha) == pytest.approx(0.8, abs=1e-6)
        closed = (stats.t.ppf(1 - alpha / 2, n - 1) + stats.t.ppf(0.8, n - 1)) * 2.0 / np.sqrt(n)
        assert gain == pytest.approx(closed, rel=within)  # the approximation is close, closer with more units
    # many units: the normal form with the standard error sd / sqrt(n)
    assert detectable_gain_t(1.0, 4000, 0.05) == pytest.approx(
        detectable_gain_normal(1.0 / np.sqrt(4000), 0.05), rel=1e-3
    )
    assert detectable_gain_normal(1.0, 0.05) == pytest.approx(1.959964 + 0.841621, rel=1e-6)


def test_detectable_gain_is_detected_four_times_in_five_in_simulation():
    n, alpha = 6, 0.01
    gain = detectable_gain_t(1.0, n, alpha)
    samples = np.random.default_rng(4).normal(gain, 1.0, size=(20000, n))
    t = samples.mean(axis=1) / (samples.std(axis=1, ddof=1) / np.sqrt(n))
    assert np.mean(np.abs(t) > stats.t.ppf(1 - alpha / 2, n - 1)) == pytest.approx(0.8, abs=0.015)


def test_detectable_gain_degenerate_cases_and_the_too_small_reading():
    assert np.isnan(detectable_gain_t(1.0, 1, 0.05)) and np.isnan(detectable_gain_t(np.nan, 5, 0.05))
    assert np.isnan(detectable_gain_t(0.0, 3, 0.05))  # equal gains on 3 units decide nothing
    assert detectable_gain_t(0.0, 5, 0.05) == 0.0  # ... on 5 the test takes them as exact
    assert np.isnan(detectable_gain_normal(np.nan, 0.05))
    assert with_power("undecided", 2.2, 10.0) == TOO_SMALL
    assert with_power("undecided", 12.0, 10.0) == "undecided"  # the run could have seen the paper's gain
    assert with_power("holds", 2.2, 10.0) == "holds" and with_power("undecided", np.nan, 10.0) == "undecided"
    assert with_power("undecided", 2.2, np.nan) == "undecided"


def test_an_interval_that_leaves_out_the_papers_gain_rules_it_out():
    """+0.1 [-1.6, +1.7] against the paper's +3.2: undecided, but not the paper's size; checked
    before the detectable gain, and only for undecided claims."""
    assert with_power("undecided", 3.2, 2.3, (-1.6, 1.7)) == RULED_OUT
    assert with_power("undecided", 3.2, 5.0, (-4.0, 1.7)) == RULED_OUT  # too small, yet the gain is below it
    assert with_power("undecided", 3.2, 2.3, (-1.6, 3.5)) == "undecided"
    assert with_power("undecided", -2.0, 9.0, (-1.0, 4.0)) == RULED_OUT  # a paper's loss, above the interval
    assert with_power("holds", 3.2, 2.3, (0.5, 1.7)) == "holds"
    # the interval at 0.05 / m by hand: t_{0.995, 4} = 4.6041 for m = 5 on 5 gains of sd 2
    low, high = family_interval(1.0, 2.0, 5, 0.05 / 5)
    assert high == pytest.approx(1.0 + 4.6041 * 2.0 / np.sqrt(5), abs=1e-3) and low == pytest.approx(2.0 - high)
    assert family_interval(1.0, 0.5, 40, 0.05, standard_error=0.25) == pytest.approx((1.0 - 0.49, 1.0 + 0.49), abs=1e-3)
    assert np.isnan(family_interval(1.0, 0.0, 5, 0.05)[0])


def test_family_columns_correct_members_only_and_count_shared_models_once():
    tests = pd.DataFrame(
        {
            "mean_gain": [5.0, 5.0, 1.0, 3.0],
            "p_value": [0.01, 0.01, 0.4, 0.02],
            "sd": [2.0, 2.0, 3.0, 2.0],
            "n": [5, 5, 5, 5],
            "paper_gain": [4.0, 4.0, 0.5, np.nan],
        }
    )
    out = family_columns(tests, hypotheses=["a", "a", "b", "c"], members=[True, True, True, False])
    assert list(out["family_tests"].iloc[:3]) == [2, 2, 2] and pd.isna(out["family_tests"].iloc[3])
    assert out["p_holm"].iloc[:3].tolist() == pytest.approx([0.02, 0.02, 0.4]) and np.isnan(out["p_holm"].iloc[3])
    assert out["verdict_holm"].iloc[0] == "holds"
    # detectable at 0.05 / 2: 3 points of sd on 5 units cannot see the paper's 0.5
    assert out["detectable_gain"].iloc[2] == pytest.approx(detectable_gain_t(3.0, 5, 0.025))
    assert out["reading"].iloc[2] == TOO_SMALL and out["reading"].iloc[0] == "holds"
    assert family_sentence(out, "2 claims").startswith(f"{FAMILY_PREFIX}: 2 tests (2 claims), Holm's correction")
    bootstrap = family_columns(
        pd.DataFrame({"mean_gain": [1.0], "p_value": [0.2], "sd": [np.nan], "n": [40], "standard_error": [0.5]})
    )
    assert bootstrap["detectable_gain"].iloc[0] == pytest.approx(detectable_gain_normal(0.5, 0.05))


def test_the_front_page_keeps_the_family_sentence_before_the_claims(tmp_path):
    from labelprop.reporting import front_page

    assert front_page.FAMILY_LINE == FAMILY_PREFIX
    page = tmp_path / "reading.md"
    page.write_text(f"Intro.\n\n| a |\n|---|\n| 1 |\n\n{FAMILY_PREFIX}: 3 tests.\n\n- x: **holds**.\n")
    assert front_page._reading(page) == [
        "| a |",
        "|---|",
        "| 1 |",
        "",
        f"{FAMILY_PREFIX}: 3 tests.",
        "",
        "- x: **holds**.",
    ]

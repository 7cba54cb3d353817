"""Paper 2's Table 3 ablation: map accuracy of every cell of the grid (labelprop.mapping.ablation)
per scene, with a floor and the segment oracles as ceilings, and paper 2's claims tested cell
against cell, paired by scene, as one family with Holm's correction (labelprop.evaluation.family).

No timings: the dense CRF's seconds stay in each cell's JSON, so two runs give the same table."""

from __future__ import annotations

import numpy as np
import pandas as pd

from labelprop.evaluation.family import family_columns, family_sentence, gain_text
from labelprop.evaluation.multiple_testing import CORRECTION
from labelprop.evaluation.paired import TEST_NAME, claim_verdict, mean_interval, paired_t
from labelprop.mapping.cells import FUSIONS, PAPER_BASELINE, PAPER_OURS, cell_name
from labelprop.paper_numbers import PAPER2_TABLE3_AVERAGE

FLOOR = "floor: most frequent class of the other scenes"
CEILING = "ceiling (ORACLE): segments given their true majority class"

# (claim, better cell, worse cell): each switch of Table 3 on its own, the rest held fixed
CLAIMS = [
    ("ours beats the baseline (Table 3)", PAPER_OURS, PAPER_BASELINE),
    (
        "consistent segments beat independent ones (SVM scores, vote)",
        ("consistent", "svm", "vote"),
        ("independent", "svm", "vote"),
    ),
    ("semantic transfer helps the vote", ("consistent", "transferred", "vote"), ("consistent", "svm", "vote")),
    (
        "semantic transfer helps the dense CRF",
        ("consistent", "transferred", "crf_geometric"),
        ("consistent", "svm", "crf_geometric"),
    ),
    (
        "the dense CRF beats the vote (consistent, transferred)",
        ("consistent", "transferred", "crf_geometric"),
        ("consistent", "transferred", "vote"),
    ),
    (
        "the dense CRF beats the vote (independent, SVM)",
        ("independent", "svm", "crf_geometric"),
        ("independent", "svm", "vote"),
    ),
    (
        "carried segments help (transferred, dense CRF)",
        ("consistent", "transferred", "crf_geometric"),
        ("consistent_nocarry", "transferred", "crf_geometric"),
    ),
    (
        "equation 4's geometric mean beats the arithmetic mean",
        ("consistent", "transferred", "crf_geometric"),
        ("consistent", "transferred", "crf_arithmetic"),
    ),
    (
        "equation 4's geometric mean beats the vote fractions",
        ("consistent", "transferred", "crf_geometric"),
        ("consistent", "transferred", "crf_votes"),
    ),
]


def role(cell: tuple[str, str, str]) -> str:
    if cell == PAPER_BASELINE:
        return "paper 2's baseline"
    if cell == PAPER_OURS:
        return "paper 2's method (ours)"
    return CEILING if cell[1] == "oracle" else ""


def floor_accuracies(truth_counts: dict[str, np.ndarray]) -> dict[str, float]:
    """Per scene: accuracy of labelling every voxel with the class most frequent among the other
    scenes' voxels (the classifier's own leave-one-scene-out data), in %."""
    out = {}
    for scene, counts in truth_counts.items():
        others = sum((c for s, c in truth_counts.items() if s != scene), np.zeros_like(counts))
        if len(truth_counts) == 1:
            others = counts
        known = counts[1:].sum()
        out[scene] = 100.0 * counts[1 + int(np.argmax(others[1:]))] / known if known else float("nan")
    return out


def ablation_table(
    cells: list[tuple[str, str, str]],
    scenes: list[str],
    accuracy: dict[tuple[str, str], float],
    truth_counts: dict[str, np.ndarray],
) -> pd.DataFrame:
    """accuracy[(cell name, scene)] in [0, 1]; truth_counts[scene] (C,) voxels per ground-truth class."""
    floor = floor_accuracies(truth_counts)
    records = [{"segments": "", "scores": "", "fusion": "", "role": FLOOR, **_with_mean({s: floor[s] for s in scenes})}]
    for cell in cells:
        values = {s: 100.0 * accuracy[(cell_name(*cell), s)] for s in scenes}
        records.append(
            {"segments": cell[0], "scores": cell[1], "fusion": cell[2], "role": role(cell), **_with_mean(values)}
        )
    return pd.DataFrame.from_records(records)


def _with_mean(values: dict[str, float]) -> dict[str, float]:
    """The scenes' values, their mean and its 95 % t-interval over the scenes (the claims' test,
    of the values against zero)."""
    mean, low, high = mean_interval(list(values.values()))
    return {**values, "mean": mean, "ci_low": low, "ci_high": high}


def claim_tests(table: pd.DataFrame, scenes: list[str]) -> pd.DataFrame:
    """Each claim's mean gain over the scenes (points of accuracy), 95 % interval, p and verdict,
    then the family's columns: Holm's correction over the claims, the detectable gain, and paper
    2's own gain where its Table 3 gives one (ours against the baseline)."""
    records = []
    for claim, better, worse in CLAIMS:
        test = paired_t(_scenes_of(table, better, scenes), _scenes_of(table, worse, scenes))
        paper = (better, worse) == (PAPER_OURS, PAPER_BASELINE)
        records.append(
            {
                "claim": claim,
                "better": cell_name(*better),
                "worse": cell_name(*worse),
                "scenes": test["n"],
                "mean_gain": test["mean_gain"],
                "sd": test["sd"],
                "ci_low": test["ci_low"],
                "ci_high": test["ci_high"],
                "p_value": test["p_value"],
                "verdict": claim_verdict(test["mean_gain"], test["p_value"]),
                "test": TEST_NAME,
                "paper_gain": PAPER2_TABLE3_AVERAGE[1] - PAPER2_TABLE3_AVERAGE[0] if paper else float("nan"),
            }
        )
    tests = pd.DataFrame.from_records(records)
    return family_columns(tests, units="scenes", hypotheses=zip(tests["better"], tests["worse"]))


def _scenes_of(table: pd.DataFrame, cell: tuple[str, str, str], scenes: list[str]) -> np.ndarray:
    match = table[(table.segments == cell[0]) & (table.scores == cell[1]) & (table.fusion == cell[2])]
    return match[scenes].to_numpy(dtype=np.float64)[0]


def limiting_part(best_cell: float, best_ceiling: float) -> str:
    """What holds the maps back, read off the ceilings: given each segment its true class, the
    maps reach `best_ceiling`, so the classifier's scores cost best_ceiling - best_cell points and
    the segments themselves 100 - best_ceiling; the larger loss is named."""
    if not (np.isfinite(best_cell) and np.isfinite(best_ceiling)):
        return "."
    if best_ceiling - best_cell > 100.0 - best_ceiling:
        return ": the segments are not what holds the maps back; the classifier's scores are."
    return ": the classifier's scores are not what holds the maps back; the segments are."


def reading(table: pd.DataFrame, tests: pd.DataFrame, scenes: list[str]) -> str:
    """Markdown paragraph and list stating which of paper 2's claims the ablation supports."""

    def mean_of(cell):
        return float(np.mean(_scenes_of(table, cell, scenes)))

    floor = float(table.loc[table.role == FLOOR, "mean"].iloc[0])
    ceilings = table[table.role == CEILING]
    best_of = table[(table.role != FLOOR) & (table.role != CEILING)]
    best = best_of.sort_values("mean", ascending=False, kind="stable").iloc[0]
    same = all(
        np.array_equal(
            _scenes_of(table, ("consistent_nocarry", "svm", f), scenes),
            _scenes_of(table, ("independent", "svm", f), scenes),
        )
        for f in FUSIONS
    )
    lines = [
        f"Mean voxel accuracy over the {len(scenes)} mapping scenes ({', '.join(scenes)}): the floor is {floor:.1f} %, "
        f"paper 2's baseline {mean_of(PAPER_BASELINE):.1f} %, its method {mean_of(PAPER_OURS):.1f} %, "
        "and the best cell "
        f"({best.segments}, {best.scores} scores, {best.fusion}) {best['mean']:.1f} %. The segment oracles reach "
        + ", ".join(f"{r['mean']:.1f} % ({r.segments})" for _, r in ceilings.iterrows())
        + limiting_part(best["mean"], ceilings["mean"].max())
        + (
            " Without carried segments the consistent segmentation is the per-frame one with its ids renamed: with SVM "
            "scores its cells equal the independent ones on every scene, so all it adds is semantic transfer."
            if same
            else ""
        ),
        "",
        f"The best cell is the largest of {len(best_of)} cells' means, picked after the fact and not tested: the "
        "largest of many noisy means overstates its cell.",
        "",
        f"Each claim, tested cell against cell on the same scenes ({TEST_NAME}, 95 % interval, "
        f"a claim holds at p < 0.05 before the correction and at {CORRECTION}-adjusted p < 0.05 after it; "
        f"with {len(scenes)} scenes only large, consistent gains can):",
        "",
        family_sentence(tests, f"{len(tests)} claims of one metric, voxel accuracy"),
        "",
    ]
    return "\n".join(lines + claim_lines(tests)) + "\n"


def claim_lines(tests: pd.DataFrame) -> list[str]:
    """One line per claim: the mean gain over the scenes, its interval, p before and after the
    correction, the detectable gain, and the verdict after the correction."""
    return [
        f"- {t.claim}: {gain_text(t, unit=' points')}: **{t.reading}** (after {CORRECTION}'s correction; "
        f"uncorrected: {t.verdict})."
        for _, t in tests.iterrows()
    ]

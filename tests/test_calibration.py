"""Confidence calibration (labelprop.calibration): counts, ECE on a hand-computed case, the
isotonic map, leave-one-keyframe-out that never touches an evaluation frame, and the
reliability diagram's panels and curves."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import smoke_config
from labelprop.calibration.counts import LEVELS, frame_counts
from labelprop.calibration.ece import RAW, expected_calibration_error
from labelprop.calibration.fit import fit_isotonic
from labelprop.calibration.holdout import holdout_counts, holdout_keyframes
from labelprop.calibration.runners import method_runner
from labelprop.calibration.table import MethodCounts, calibration_table
from labelprop.classes import ClassSet
from labelprop.figures.calibration import AFTER, BEFORE, reliability_figure
from labelprop.figures.common import read_figure
from labelprop.propagation.config_groups import method_settings
from labelprop.split import split_keyframes


def counts_of(cells: dict[int, tuple[int, int]]) -> np.ndarray:
    """(256, 2) counts from {level: (wrong, right)}."""
    counts = np.zeros((LEVELS, 2), np.int64)
    for level, (wrong, right) in cells.items():
        counts[level] = (wrong, right)
    return counts


def test_frame_counts_leave_out_unknown_truth_and_count_unlabelled_as_wrong():
    truth = np.array([[1, 2, 0], [2, 2, 1]])
    labels = np.array([[1, 1, 1], [2, 0, 1]])
    confidence = np.array([[1.0, 0.2, 1.0], [0.2, 0.0, 1.0]])
    counts = frame_counts(labels, confidence, truth)
    assert counts.sum() == 5  # the pixel of class 0 is left out
    assert counts[255].tolist() == [0, 2] and counts[51].tolist() == [1, 1] and counts[0].tolist() == [1, 0]


def test_ece_by_hand():
    """10 pixels at confidence 1.0, 8 right (gap 0.2); 10 at 0.2, 5 right (gap 0.3): ECE = 0.25."""
    counts = counts_of({255: (2, 8), 51: (5, 5)})
    assert expected_calibration_error(counts) == pytest.approx(0.25)
    truthful = RAW.copy()
    truthful[255], truthful[51] = 0.8, 0.5  # confidence equal to each level's accuracy
    assert expected_calibration_error(counts, truthful) == pytest.approx(0.0)
    # two levels in one bin pool before the gap is taken: 0.9 and 1.0 average 0.95, accuracy 0.95
    assert expected_calibration_error(counts_of({230: (1, 9), 255: (0, 10)})) == pytest.approx(
        abs(0.95 - (230 / 255 + 1) / 2)
    )


def test_isotonic_map_is_monotone_and_fits_the_accuracies():
    counts = counts_of({51: (5, 5), 128: (2, 2), 255: (2, 8)})  # 0.5, 0.5, 0.8 right
    mapped = fit_isotonic(counts)
    assert np.all(np.diff(mapped) >= 0)
    assert mapped[51] == pytest.approx(0.5) and mapped[128] == pytest.approx(0.5) and mapped[255] == pytest.approx(0.8)
    assert mapped[0] == pytest.approx(0.5)  # below the data: the nearest fitted value
    inverted = fit_isotonic(counts_of({51: (2, 8), 255: (8, 2)}))  # more confident, less right: pooled
    assert inverted[51] == pytest.approx(0.5) and inverted[255] == pytest.approx(0.5)
    assert np.array_equal(fit_isotonic(np.zeros((LEVELS, 2))), RAW)


@pytest.mark.parametrize(
    "propagate, held",
    [
        (["a", "b", "c", "d"], ["b", "c"]),
        (["a", "b"], ["a", "b"]),
        (["a"], []),
    ],
)
def test_interior_keyframes_are_held_out_else_every_one(propagate, held):
    assert holdout_keyframes(propagate) == held


class RecordingStore:
    """A frame store that notes every frame whose annotation is read."""

    def __init__(self, store):
        self._store = store
        self.read: set[str] = set()

    def __getattr__(self, name):
        return getattr(self._store, name)

    def label(self, frame_id):
        self.read.add(frame_id)
        return self._store.label(frame_id)


def test_the_fit_never_reads_or_propagates_an_evaluation_frame(synthetic_store):
    split = split_keyframes(synthetic_store.keyframes, 0.5, 0, synthetic_store.name)
    evaluate = set(split["evaluate"])
    assert evaluate and len(split["propagate"]) >= 2
    store = RecordingStore(synthetic_store)
    config = smoke_config()
    palette = ClassSet.from_dict(config["classes"]["propagation"]).palette
    runner = method_runner(
        "projection_votes",
        store,
        synthetic_store.poses_gt(),
        None,
        method_settings(config, "projection_votes"),
        palette,
    )
    calls = []

    def recording(propagate, targets, out):
        calls.append((list(propagate), list(targets)))
        return runner(propagate, targets, out)

    counts, held = holdout_counts(store, split["propagate"], recording)
    assert held and set(held) <= set(split["propagate"]) and counts.sum() > 0
    for propagate, targets in calls:
        assert not (set(propagate) | set(targets)) & evaluate
    assert store.read and not store.read & evaluate


def method(name, fit, evaluation) -> MethodCounts:
    return MethodCounts(name, "v", fit, 1, evaluation, 1)


def test_table_reports_ece_before_and_after_in_percent():
    over = counts_of({255: (2, 8), 51: (5, 5)})  # fit and evaluation alike: the map removes the gap
    row = calibration_table([method("projection", over, over)]).iloc[0]
    assert row["ece_before"] == pytest.approx(25.0) and row["ece_after"] == pytest.approx(0.0)
    assert row["accuracy"] == pytest.approx(65.0) and row["confidence_after"] == pytest.approx(65.0)


def colour_near(pixels: np.ndarray, colour, tolerance: int = 40) -> np.ndarray:
    rgb = np.array([int(colour[i : i + 2], 16) for i in (1, 3, 5)])
    return np.abs(pixels.astype(int) - rgb).max(axis=2) <= tolerance


def test_reliability_diagram_draws_raw_below_the_diagonal_and_calibrated_on_it(tmp_path):
    """Overconfident raw curve (1.0 -> 80 % right, 0.2 -> 50 %), calibrated points on the diagonal;
    one panel per method, the ECE in the title."""
    from matplotlib.colors import to_hex

    over = counts_of({255: (2, 8), 51: (5, 5)})
    reliability_figure([method("projection", over, over), method("projection_votes", over, over)], tmp_path / "r.png")
    image, panels = read_figure(tmp_path / "r.png")
    assert [p.title.splitlines()[0] for p in panels] == ["projection", "projection_votes"]
    assert "ECE 25.0 -> 0.0 %" in panels[0].title
    x0, y0, x1, y1 = panels[0].box

    def at(x: float, y: float, colour: str) -> bool:  # the colour within 6 px of data point (x, y)
        px, py = int(round(x0 + x * (x1 - x0))), int(round(y1 - y * (y1 - y0)))
        return bool(colour_near(image[py - 6 : py + 7, px - 6 : px + 7], to_hex(colour)).any())

    assert at(1.0, 0.8, BEFORE) and at(0.2, 0.5, BEFORE)  # raw: below the diagonal at 1.0, above at 0.2
    assert at(0.8, 0.8, AFTER) and at(0.5, 0.5, AFTER)  # calibrated: on it
    assert not at(0.8, 0.8, BEFORE) and not at(1.0, 0.8, AFTER)

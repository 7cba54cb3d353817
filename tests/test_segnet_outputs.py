"""Table III from SegNet scores (what the Fig. 6 figure shows: tests/test_figures_content.py)."""

import numpy as np
import pytest

from labelprop.evaluation.table3 import gain_over_gt, runs_table, segnet_table
from labelprop.nets.experiment import iterations_for


def test_table3_puts_the_paper_beside_ours_and_computes_the_gain():
    def runs(*globals_and_ious):
        return [{"seed": k, "global": g, "per_class": 0.5, "iou": i} for k, (g, i) in enumerate(globals_and_ious)]

    rows = [{"trainset": t, "images": 10, "gt_images": 5, "prop_images": 5, "iterations": 40, "runs": r}
            for t, r in (("gt", runs((0.60, 0.30), (0.64, 0.30), (0.62, 0.33))),
                         ("prop-small", runs((0.6, 0.3), (0.6, 0.3), (0.6, 0.3))),
                         ("gt+prop-large", runs((0.70, 0.32), (0.60, 0.32), (0.74, 0.35))))]
    table = segnet_table(rows)
    assert list(table.train_set) == ["GT", "Prop-small", "GT+Prop-large"] and list(table.seeds) == [3, 3, 3]
    assert table.loc[0, "global"] == pytest.approx(62.0) and table.loc[0, "global_std"] == pytest.approx(2.0)
    assert table.loc[1, "per_class_std"] == pytest.approx(0.0)
    assert table.loc[0, "paper_global"] == 65.1 and table.loc[2, "paper_iou"] == 41.7 and table.loc[2, "paper_images"] == 2687
    long = runs_table(rows)
    assert len(long) == 9 and long.loc[8, "global"] == pytest.approx(74.0) and long.loc[8, "seed"] == 2
    gain = gain_over_gt(table, long)
    assert gain["global"] == pytest.approx(6.0) and gain["iou"] == pytest.approx(2.0)
    assert gain["paired_global"] == pytest.approx([10.0, -4.0, 12.0]) and gain["wins_global"] == 2
    assert gain["paired_iou"] == pytest.approx([2.0, 2.0, 2.0]) and gain["wins_iou"] == 3 and gain["wins_per_class"] == 0
    assert gain["paper_global"] == pytest.approx(5.7) and gain["paper_iou"] == pytest.approx(5.3)
    single = segnet_table([dict(rows[0], runs=rows[0]["runs"][:1])])
    assert single.loc[0, "seeds"] == 1 and np.isnan(single.loc[0, "global_std"])


def test_iterations_follow_the_paper_split_between_small_and_large_sets():
    settings = {"iterations_small": 40000, "iterations_large": 50000}
    assert [iterations_for(t, settings) for t in ("gt", "prop-small", "gt+prop-small", "prop-large", "gt+prop-large")] == [40000] * 3 + [50000] * 2
    with pytest.raises(ValueError, match="unknown training set"):
        iterations_for("everything", settings)

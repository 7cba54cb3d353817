"""Paper 2's headline numbers of several runs side by side, read from their tables."""

from __future__ import annotations

import pandas as pd
import pytest

from labelprop.studies.mapping_comparison import comparison_frame, comparison_markdown, main
from labelprop.studies.world_comparison import ComparisonError


def write_run(root, ours: float, mapped: float):
    tables = root / "tables"
    tables.mkdir(parents=True)
    pd.DataFrame(
        {
            "scene": ["s1", "mean"],
            "frames": [150, 150],
            "mapped": [mapped, mapped],
            "mean_translation_m": [0.1, 0.1],
            "mean_rotation_deg": [3.0, 3.0],
            "up_error_deg": [0.5, 0.5],
            "height_error_cm": [1.0, 1.0],
        }
    ).to_csv(tables / "mapping_frames.csv", index=False)
    pd.DataFrame(
        {"scene": ["s1", "average"], "baseline": [60.0, 60.0], "ours": [ours, ours], "gain": [ours - 60, ours - 60]}
    ).to_csv(tables / "mapping_table3.csv", index=False)
    pd.DataFrame({"class": ["wall", "per-pixel", "per-class"], "ours": [70.0, 72.0, 20.0]}).to_csv(
        tables / "mapping_table2.csv", index=False
    )
    pd.DataFrame(
        {
            "scene": ["s1", "s2", "mean"],
            "method": ["consistent", "consistent", "consistent"],
            "ue_3d_median": [10.0, 20.0, 99.0],
            "switch_fraction": [0.02, 0.04, 0.03],
        }
    ).to_csv(tables / "mapping_table1.csv", index=False)
    return root


def test_runs_side_by_side(tmp_path):
    runs = [("default", write_run(tmp_path / "a", 70.0, 22)), ("gt poses", write_run(tmp_path / "b", 74.0, 25))]
    frame = comparison_frame(runs).set_index("number")
    assert frame.loc["Table 3 ours, %", "default"] == 70.0 and frame.loc["Table 3 ours, %", "gt poses"] == 74.0
    assert frame.loc["mapped frames per scene", "gt poses"] == 25
    assert frame.loc["Table 2 per-class, %", "default"] == 20.0
    # Table 1 rows: mean over the scene rows only (the table's own mean row is not counted twice)
    assert frame.loc["Table 1 consistent ue_3d_median", "default"] == pytest.approx(15.0)
    assert "`" in comparison_markdown(runs) and "gt poses" in comparison_markdown(runs)


def test_a_missing_run_is_named(tmp_path, capsys):
    write_run(tmp_path / "a", 70.0, 22)
    with pytest.raises(ComparisonError, match="mapping_frames.csv"):
        comparison_frame([("default", tmp_path / "a"), ("other", tmp_path / "missing")])
    assert main(["--run", f"default={tmp_path / 'a'}", "--run", f"other={tmp_path / 'missing'}"]) == 2
    assert "missing" in capsys.readouterr().err

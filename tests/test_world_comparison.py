"""The clean-vs-realistic section is read from both runs' tables."""

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from labelprop.studies.world_comparison import ComparisonError, comparison_markdown, side_by_side, table2_means


def write_run(root, global_value, variant):
    (root / "tables").mkdir(parents=True)
    rows = []
    for protocol in ("keyframes", "dense"):
        for sequence, value in (("a", global_value - 1), ("mean", global_value)):
            rows.append(
                {
                    "protocol": protocol,
                    "method": "projection",
                    "variant": variant,
                    "sequence": sequence,
                    "global": value,
                    "average_per_class": value - 10,
                    "mean_iou": value - 20,
                }
            )
    pd.DataFrame(rows).to_csv(root / "tables" / "propagation_table2.csv", index=False)
    write_differences(root / "tables" / "propagation_table2_differences.csv", [(90, 80), (85, 80), (88, 86), (92, 81)])
    (root / "tables" / "sensor_realism.md").write_text(
        "# Sensor realism\n\n| statistic | real |\n|---|---|\n| x | 1 |\n"
    )


def test_means_side_by_side_with_the_change(tmp_path):
    write_run(tmp_path / "clean", 98.0, "poses_gt")
    write_run(tmp_path / "real", 80.5, "poses_odometry")
    frame = side_by_side(
        table2_means(tmp_path / "clean/tables/propagation_table2.csv"),
        table2_means(tmp_path / "real/tables/propagation_table2.csv"),
    )
    assert list(frame["protocol"]) == ["keyframes", "dense"]
    assert frame["global_change"].tolist() == pytest.approx([-17.5, -17.5])
    assert frame["mean_iou_realistic"].tolist() == pytest.approx([60.5, 60.5])
    text = comparison_markdown(tmp_path / "clean", tmp_path / "real")
    assert (
        "poses_odometry" in text
        and "-17.5" in text
        and "| x | 1 |" in text
        and "\n# Sensor realism" not in text
        and "\n\n\n" not in text
    )


def test_a_missing_run_names_the_table_and_the_command(tmp_path):
    write_run(tmp_path / "real", 80.5, "poses_odometry")
    with pytest.raises(ComparisonError, match="make reproduce-clean"):
        comparison_markdown(tmp_path / "clean", tmp_path / "real")


def test_the_worlds_block_is_replaced_and_the_results_block_kept(tmp_path):
    from labelprop.reporting import docs_block

    readme = tmp_path / "README.md"
    readme.write_text(
        "# t\n<!-- results:begin -->\nR\n<!-- results:end -->\n<!-- worlds:begin -->\nold\n<!-- worlds:end -->\nend\n"
    )
    page = tmp_path / "worlds.md"
    page.write_text("## Clean world against realistic scenes\n")
    assert docs_block.update_readme(page, readme, block="worlds")
    text = readme.read_text()
    assert docs_block.read_block(text, block="worlds") == "## Clean world against realistic scenes\n"
    assert docs_block.read_block(text) == "R\n" and text.endswith("end\n")
    assert not docs_block.update_readme(page, readme, check=True, block="worlds")


def write_differences(path, pairs):
    """A Table II differences table of paper 1's method against optical flow, one sequence per
    (projection_paper, optical_flow) global accuracy pair, written as the workflow writes it."""
    from labelprop.evaluation.table2 import paired_differences

    records = []
    for i, (paper, flow) in enumerate(pairs):
        for method, right in (("projection_paper", paper), ("optical_flow", flow)):
            confusion = np.array([[[0, 0, 0], [0, right, 100 - right], [0, 0, 0]]] * 2)
            records.append(
                {
                    "protocol": "keyframes",
                    "method": method,
                    "variant": "v",
                    "sequence": f"s{i}",
                    "confusions": confusion,
                }
            )
    differences = paired_differences(records, pairs=[("projection_paper", "optical_flow")])
    differences.to_csv(path, index=False, float_format="%.4g")


def test_paper_claim_is_read_from_the_differences_and_corrected_over_the_worlds(tmp_path):
    from labelprop.studies.world_comparison import claim_lines, paper_claim

    path = tmp_path / "d.csv"
    write_differences(path, [(90, 80), (85, 80), (88, 86), (92, 81)])
    claim = paper_claim(path)
    assert claim["value"] == pytest.approx(7.0) and claim["units"] == 4
    gains = np.array([10.0, 5.0, 2.0, 11.0])
    half = stats.t.ppf(0.975, 3) * gains.std(ddof=1) / 2  # the t interval over the 4 sequences
    assert (claim["ci_low"], claim["ci_high"]) == pytest.approx((7.0 - half, 7.0 + half), abs=1e-3)
    assert claim["p_value"] < 0.05 and claim["verdict"] == "holds"
    lines = claim_lines({"clean world": claim, "realistic scenes": claim})
    # the same p in both worlds: Holm doubles both, above 0.05, and paper 1's +2.2 is below what 4 sequences detect
    assert f"Holm p = {2 * claim['p_value']:.2g}" in lines[0] and "over 4 sequences" in lines[0]
    assert "paper +2.2" in lines[0] and "uncorrected: holds" in lines[1]
    assert "**run too small to test the paper's effect**" in lines[1]
    assert paper_claim(tmp_path / "d.csv", protocol="dense")["units"] == 0  # no such protocol: untested


def test_the_papers_gain_is_computed_from_its_table():
    from labelprop.studies.world_comparison import paper_projection_gain

    assert f"{paper_projection_gain():+.1f}" == "+2.2"  # 96.1 - 93.9, paper 1's Table II means
    assert paper_projection_gain("mean_iou") == pytest.approx(66.2 - 52.7)

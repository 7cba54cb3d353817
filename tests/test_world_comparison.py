"""The clean-vs-realistic section is read from both runs' tables."""

import pandas as pd
import pytest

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


def test_projection_gain_interval_and_verdict(tmp_path):
    from labelprop.studies.world_comparison import projection_gain

    rows = []
    for i, (proj, flow) in enumerate([(90, 80), (85, 80), (88, 86), (92, 81)]):
        rows += [
            {"protocol": "keyframes", "method": "projection", "sequence": f"s{i}", "global": proj},
            {"protocol": "keyframes", "method": "optical_flow", "sequence": f"s{i}", "global": flow},
        ]
    rows.append({"protocol": "keyframes", "method": "projection", "sequence": "mean", "global": 0})
    path = tmp_path / "t.csv"
    pd.DataFrame(rows).to_csv(path, index=False)
    gain = projection_gain(path)
    assert gain["gain"] == pytest.approx(7.0) and gain["sequences"] == 4
    assert 2.0 <= gain["low"] < 7.0 < gain["high"] <= 11.0 and gain["verdict"] == "holds"
    assert projection_gain(path) == gain  # seeded: the same interval every run


def test_the_papers_gain_is_computed_from_its_table():
    from labelprop.studies.world_comparison import paper_projection_gain

    assert f"{paper_projection_gain():+.1f}" == "+2.2"  # 96.1 - 93.9, paper 1's Table II means
    assert paper_projection_gain("mean_iou") == pytest.approx(66.2 - 52.7)

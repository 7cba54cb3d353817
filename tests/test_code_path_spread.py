"""The code-path spread (labelprop.studies.code_path_spread) on two hand-made runs: identical
tables are named, every moved headline number is listed with its difference, and a claim whose
verdict differs between the runs is called fragile; one whose verdict stays but whose stated
reason moves is listed apart."""

from __future__ import annotations

from pathlib import Path

from labelprop.studies.code_path_spread import spread_markdown


def run(root: Path, name: str, ours: float, verdict: str, reason: str = "undecided") -> Path:
    tables = root / name / "tables"
    tables.mkdir(parents=True)
    (tables / "propagation_table2.csv").write_text(
        "protocol,method,sequence,global,mean_iou\n"
        f"dense,projection_refined,mean,{ours},80.0\ndense,projection_refined,a,99.0,70.0\n"
        "dense,optical_flow,mean,90.0,60.0\n"
    )
    (tables / "propagation_table2_differences.csv").write_text(
        "protocol,difference,sequence,metric,verdict_holm,reading\n"
        f"dense,projection_refined - optical_flow,mean,mean_iou,{verdict},{verdict}\n"
        f"dense,projection_refined - projection,mean,mean_iou,undecided,{reason}\n"
    )
    (tables / "poses.csv").write_text("sequence,ate\na,0.1\n")
    return root / name


def test_spread_names_identical_tables_moved_numbers_and_fragile_verdicts(tmp_path):
    first = run(tmp_path, "results", 96.5, "holds")
    second = run(tmp_path, "results_code_paths", 96.25, "undecided")
    text = spread_markdown(first, second)
    assert (
        "Byte-identical tables: 1 of 3 (poses.csv); differing: propagation_table2.csv, "
        "propagation_table2_differences.csv." in text
    )
    assert "| Table II dense projection_refined global | 96.50 | 96.25 | -0.25 |" in text
    assert "Largest move of a headline number: 0.25 points" in text
    assert "Numbers that did not move at all: 3 of 4." in text
    assert "(fragile): 1 of 2." in text
    assert "| Table II dense projection_refined - optical_flow mean_iou | holds | undecided |" in text
    same = spread_markdown(first, run(tmp_path, "results_same", 96.5, "holds"))
    assert "Byte-identical tables: 3 of 3" in same and "(fragile): 0 of 2." in same
    assert "another reason for it (an undecided claim: the paper's effect ruled out, or the run too small" in same
    assert same.rstrip().endswith("to test it): 0 of 2.")
    reason = spread_markdown(first, run(tmp_path, "results_reason", 96.5, "holds", "the paper's effect ruled out"))
    assert "(fragile): 0 of 2." in reason and "to test it): 1 of 2." in reason
    assert (
        "| Table II dense projection_refined - projection mean_iou | undecided | undecided | the paper's effect"
        in reason
    )

"""The README stays a front page: short, its headline block generated from a run, every link
of the README and docs/ pointing at a file that exists."""

from __future__ import annotations

import re
import subprocess
import sys

import pytest

from conftest import REPO
from labelprop.errors import InputError
from labelprop.reporting import docs_block, front_page

README_MAX_LINES = 200
LINK = re.compile(r"\]\(([^)\s]+)\)")


def test_readme_is_a_front_page():
    text = (REPO / "README.md").read_text()
    assert len(text.splitlines()) <= README_MAX_LINES
    for block in ("headline", "runtime", "test_time"):
        docs_block.block_span(text, "README.md", block)  # raises when the markers are missing


@pytest.mark.parametrize(
    "page", ["README.md", *sorted(p.relative_to(REPO).as_posix() for p in (REPO / "docs").glob("*.md"))]
)
def test_every_relative_link_points_at_a_file(page):
    path = REPO / page
    broken = []
    for target in LINK.findall(path.read_text()):
        if target.startswith(("http://", "https://", "mailto:", "#")):
            continue
        file = target.split("#", 1)[0]
        if file and not (path.parent / file).exists():
            broken.append(target)
    assert not broken, f"{page} links to missing files: {broken}"


def _tables(tmp_path):
    tables = tmp_path / "results" / "tables"
    tables.mkdir(parents=True)
    (tmp_path / "results" / "summary.md").write_text(
        "## Headline\n\n- experiment: `paper`; sequences: a\n- Hydra overrides: none\n"
        "- code: commit `abc` (clean working tree)\n"
    )
    (tables / "propagation_table2_reading.md").write_text(
        "**Protocol `keyframes`**: mean.\n\n| method | global |\n|---|---|\n| projection | 92.4 [88.4, 96.3] |\n\n"
        "- projection beats the baseline: **holds**.\n\n**Protocol `dense`**: mean.\n\n| method | global |\n|---|---|\n"
        "| projection | 11.1 |\n"
    )
    (tables / "mapping_table3.csv").write_text(
        "scene,baseline,ours,gain,voxels,paper_baseline,paper_ours\nscene1,91.54,93,1.462,25629,88.61,91.73\n"
        "average,75.29,75.89,0.6069,14412,84.36,87.6\n"
    )
    return tmp_path / "results"


def test_front_page_copies_the_keyframe_rows_and_the_csv_cells(tmp_path):
    text = front_page.front_page(_tables(tmp_path))
    assert "| projection | 92.4 [88.4, 96.3] |" in text and "- projection beats the baseline: **holds**." in text
    assert "11.1" not in text  # the dense protocol stays on the stage page
    assert "| 75.29 | 75.89 | 84.36 | 87.6 |" in text  # the average row, as the CSV spells it
    assert "93" not in text.split("Paper 2, Table 3")[1]  # not a scene row
    assert "- code: commit `abc` (clean working tree)" in text and "Hydra overrides" not in text
    assert "Table III" not in text  # a table the run did not build is left out


def test_front_page_says_what_is_missing(tmp_path):
    with pytest.raises(InputError, match="no tables yet"):
        front_page.front_page(tmp_path)
    (tmp_path / "tables").mkdir()
    with pytest.raises(InputError, match="none of the papers' tables"):
        front_page.front_page(tmp_path)
    result = subprocess.run(
        [sys.executable, "-m", "labelprop.reporting.front_page", "--results", str(tmp_path)],
        capture_output=True,
        text=True,
    )
    assert result.returncode == 2 and "none of the papers' tables" in result.stderr


def test_a_run_sized_to_decide_sets_its_verdict_beside_the_default_runs(tmp_path):
    """experiment=mapping_power's Table 3 claim comes after the default run's, under its own run
    and commit; a power run that has not run yet adds nothing."""
    results = _tables(tmp_path)
    claim = "Paper 2's claim, ours beats the baseline, over 4 scenes: +1.9 points: **run too small**."
    (results / "tables" / "mapping_table3.md").write_text(f"# Table 3\n\n{claim}\n")
    power = tmp_path / "results_mapping_power"
    (power / "tables").mkdir(parents=True)
    decided = "Paper 2's claim, ours beats the baseline, over 16 scenes: +2.0 points [+1.1, +2.9]: **holds**."
    (power / "tables" / "mapping_table3.md").write_text(f"# Table 3\n\n{decided}\n\nnotes\n")
    (power / "summary.md").write_text("- experiment: `mapping_power`; sequences: p1\n- code: commit `def` (clean)\n")
    text = front_page.front_page(results, [power, tmp_path / "results_never_run"])
    default, powered = text.split("**With power to decide**")
    assert claim in default and decided not in default
    assert "Run `results_mapping_power/`" in powered and "- code: commit `def` (clean)" in powered
    assert powered.index("commit `def`") < powered.index(decided) and "results_never_run" not in powered
    assert "With power to decide" not in front_page.front_page(results, [tmp_path / "results_never_run"])


def test_a_converged_table3_run_sets_paper_1s_verdict_beside_the_default_runs(tmp_path):
    """experiment=table3_power's reading: its family sentence, claim lines and closing verdict
    come under its own run and commit, without its table rows."""
    results = _tables(tmp_path)
    power = tmp_path / "results_table3_power"
    (power / "tables").mkdir(parents=True)
    claim = "- GT+Prop-large beats GT (trained to convergence, 16 seeds): mean IoU +4.0 [+2.0, +6.0]: **holds**."
    family = "Family of claims: 3 tests (1 claim x 3 metrics), Holm's correction at 5 % over all of them."
    closing = "Every model trained until its score on the validation sequences stopped improving, so ..."
    (power / "tables" / "propagation_table3_reading.md").write_text(
        "**Table III of the run**: ...\n\n| training set | images |\n|---|---|\n| GT | 12 |\n\n"
        f"Paper 1's claims, gain seed against seed ...\n\n{family}\n\n{claim}\n\n{closing}\n"
    )
    (power / "summary.md").write_text("- experiment: `table3_power`; sequences: dorm\n- code: commit `abc` (clean)\n")
    powered = front_page.front_page(results, [power]).split("**With power to decide**")[1]
    assert "Run `results_table3_power/`" in powered and "| GT | 12 |" not in powered
    assert powered.index("commit `abc`") < powered.index(family) < powered.index(claim) < powered.index(closing)

"""Every generated docs block names the run it came from and that run's commit, so a block left
from an older run than its neighbours is caught (labelprop.reporting.docs_block.run_provenance)."""

from __future__ import annotations

from pathlib import Path

from labelprop.reporting import docs_block

REPO = Path(__file__).resolve().parents[1]
PAGES = [REPO / "README.md", *sorted((REPO / "docs").glob("*.md"))]
# the blocks `make docs` always fills from the default run (results/)
DEFAULT_RUN_BLOCKS = {
    ("README.md", "headline"),
    ("results.md", "results"),
    ("propagation.md", "table2"),
    ("segnet.md", "table3"),
}


def fake_run(root: Path, commit: str, dirty: bool = False) -> Path:
    (root / "tables").mkdir(parents=True)
    state = "with uncommitted changes (3 changed or untracked files)" if dirty else "(clean working tree)"
    (root / "summary.md").write_text(f"# Summary\n\n- experiment: `paper`\n- code: commit `{commit}` {state}\n")
    return root


def test_a_page_of_a_run_names_the_run_folder_and_its_commit(tmp_path):
    run = fake_run(tmp_path / "results_clean", "0123abc")
    reading = run / "tables" / "propagation_table2_reading.md"
    reading.write_text("reading\n")
    assert docs_block.run_provenance(reading) == "<!-- generated from the run in results_clean/ at commit 0123abc -->"
    assert docs_block.run_provenance(run / "summary.md") == docs_block.run_provenance(reading)
    dirty = fake_run(tmp_path / "results", "fedcba9", dirty=True)
    assert docs_block.run_provenance(dirty / "summary.md").endswith("at commit fedcba9 with uncommitted changes -->")
    (tmp_path / "build").mkdir()
    (tmp_path / "build" / "test_suite.md").write_text("n tests\n")
    assert docs_block.run_provenance(tmp_path / "build" / "test_suite.md") is None


def test_the_block_carries_the_line_and_reads_it_back(tmp_path):
    run = fake_run(tmp_path / "results", "abc1234")
    page = tmp_path / "page.md"
    page.write_text(
        "# Page\n<!-- table2:begin -->\nold\n<!-- table2:end -->\n<!-- test_time:begin -->\nx\n<!-- test_time:end -->\n"
    )
    (run / "reading.md").write_text("new reading\n")
    assert docs_block.update_readme(run / "reading.md", page, block="table2")
    runs = {b["block"]: b for b in docs_block.block_runs(page.read_text())}
    assert runs["table2"] == {"block": "table2", "run": "results", "commit": "abc1234", "dirty": False}
    assert runs["test_time"]["run"] is None
    assert "new reading\n" in docs_block.read_block(page.read_text(), block="table2")
    assert not docs_block.update_readme(run / "reading.md", page, check=True, block="table2")


def test_the_committed_blocks_of_one_run_come_from_one_commit():
    """`make docs` after `make reproduce` rewrites every block of the default run: one left from
    an older run would name another commit. Blocks of the other studies' runs (results_clean/,
    ...) agree among themselves the same way."""
    by_run: dict[str, set] = {}
    missing = []
    for page in PAGES:
        for block in docs_block.block_runs(page.read_text()):
            if block["run"] is not None:
                by_run.setdefault(block["run"], set()).add((block["commit"], page.name, block["block"]))
            elif (page.name, block["block"]) in DEFAULT_RUN_BLOCKS:
                missing.append(f"{page.name}:{block['block']}")
    assert not missing, f"blocks of the default run without the line naming it (rerun make docs): {missing}"
    assert "results" in by_run
    for run, blocks in by_run.items():
        commits = {commit for commit, _, _ in blocks}
        assert len(commits) == 1, f"blocks of {run}/ come from {len(commits)} commits: {sorted(blocks)}"

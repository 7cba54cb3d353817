"""docs/development.md's code map is what the sources say (labelprop.reporting.code_map)."""

from __future__ import annotations

from pathlib import Path

from labelprop.reporting.code_map import code_map, stages
from labelprop.reporting.docs_block import read_block

ROOT = Path(__file__).resolve().parents[1]


def test_the_committed_code_map_matches_the_sources():
    page = ROOT / "docs" / "development.md"
    assert read_block(page.read_text(), page, "code_map") == code_map(ROOT), (
        "docs/development.md's code map is out of date: run "
        "python -m labelprop.reporting.code_map --write docs/development.md"
    )


def test_every_rule_file_is_a_stage_with_its_scripts_and_groups():
    found = {stage.name: stage for stage in stages(ROOT)}
    rule_files = {p.stem for p in (ROOT / "workflow" / "rules").glob("*.smk")} - {"common"}
    assert set(found) == rule_files
    assert "propagate_projection" in found["propagation"].scripts
    assert "propagation" in found["propagation"].packages
    assert {"crf", "projection", "superpixels"} <= set(found["propagation"].groups)
    assert found["segnet"].groups and "segnet" in found["segnet"].groups
    every_script = {s for stage in found.values() for s in stage.scripts}
    assert every_script == {p.stem for p in (ROOT / "workflow" / "scripts").glob("*.py")}


def test_a_new_rule_file_appears_with_what_it_reads(tmp_path):
    (tmp_path / "workflow" / "rules").mkdir(parents=True)
    (tmp_path / "workflow" / "scripts").mkdir()
    (tmp_path / "workflow" / "rules" / "common.smk").write_text(
        'def depth_dir(sequence):\n    return CFG["dataset"]["root"]\n'
    )
    (tmp_path / "workflow" / "rules" / "depth.smk").write_text(
        "# depth: holes filled in every frame. More words.\n"
        'rule fill:\n    input: lambda w: depth_dir(w.sequence)\n    params: stage_params("odometry")\n'
        '    script:\n        "../scripts/fill_depth.py"\n'
    )
    (tmp_path / "workflow" / "scripts" / "fill_depth.py").write_text(
        "from labelprop.io import FrameStore\nfrom labelprop.poses.estimate import estimate_poses\n"
    )
    table = code_map(tmp_path)
    row = [line for line in table.splitlines() if line.startswith("| depth |")]
    assert row == [
        "| depth | holes filled in every frame | `workflow/rules/depth.smk` | `fill_depth` | `poses` | "
        "`dataset`, `odometry` |"
    ]

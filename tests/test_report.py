"""Report: table pages, the config reference in the docs, and `snakemake --report` on a tiny run
(opened in headless Chromium when it is installed)."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from labelprop.config.describe import markdown_table, rows
from labelprop.config.schema import Config
from labelprop.io.tables import write_table
from labelprop.reporting.report_html import markdown_title_and_notes, table_html, write_table_html

REPO = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake", "-s", str(REPO / "Snakefile")]
SMOKE = 'overrides=["experiment=smoke"]'


def test_config_docs_list_every_key():
    documented = (REPO / "docs" / "config.md").read_text()
    keys = [key for key, _, _ in rows(Config, "", {})]
    assert len(keys) > 100 and "crf.potts" in keys and "experiment.sweeps.potts" in keys
    missing = [k for k in keys if f"| `{k}` |" not in documented]
    assert not missing, f"docs/config.md lacks {missing}: regenerate it with make docs"


def test_describe_reads_defaults_and_comments():
    table = markdown_table(["experiment=smoke"])
    line = next(row for row in table.splitlines() if row.startswith("| `crf.potts` |"))
    assert "`2.5`" in line and "Potts weight b" in line
    assert "| `experiment.name` | `smoke` |" in table


def test_table_page_keeps_title_values_and_notes(tmp_path):
    frame = pd.DataFrame({"sequence": ["a", "mean"], "global": [91.234567, 80.0]})
    write_table(
        frame, tmp_path / "t.csv", tmp_path / "t.md", title="Table X: something", notes="first note\n\nsecond <note>"
    )
    assert markdown_title_and_notes((tmp_path / "t.md").read_text()) == (
        "Table X: something",
        "first note\n\nsecond <note>",
    )
    write_table_html(tmp_path / "t.csv", tmp_path / "t.md", tmp_path / "t.html")
    page = (tmp_path / "t.html").read_text()
    assert "<h2>Table X: something</h2>" in page and "91.23" in page and "second &lt;note&gt;" in page
    assert page.count("<tr") == 3
    assert "<table" in table_html(frame)


def chromium() -> str | None:
    return shutil.which("chromium") or shutil.which("chromium-browser")


def headless(*args: str, profile: Path) -> subprocess.CompletedProcess:
    flags = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--no-first-run",
        f"--user-data-dir={profile}",
        "--virtual-time-budget=8000",
    ]
    return subprocess.run([chromium(), *flags, *args], capture_output=True, text=True, timeout=120)


@pytest.mark.workflow
def test_report_gathers_tables_and_figures(tmp_path):
    targets = ["results/report/tables/propagation_table1.html", "results/figures/frames/dorm.png"]
    built = subprocess.run(
        [*SNAKEMAKE, "--directory", str(tmp_path), "-j2", *targets, "--config", SMOKE],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert built.returncode == 0, built.stderr[-3000:]
    page = (tmp_path / "results" / "report" / "tables" / "propagation_table1.html").read_text()
    assert "hotel-umd" in page and "paper_kf_all" in page
    report = tmp_path / "report.html"
    made = subprocess.run(
        [*SNAKEMAKE, "--directory", str(tmp_path), "--report", str(report), *targets, "--config", SMOKE],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert made.returncode == 0, made.stderr[-3000:]
    text = report.read_text()
    for expected in ("Paper 1: label propagation", "Data (Table I)", "propagation_table1.html", "dorm.png", "Frames"):
        assert expected in text, expected
    if chromium() is None:
        pytest.skip("chromium not installed: the report was built but not opened (apt-get install chromium)")
    dom = headless("--dump-dom", report.as_uri(), profile=tmp_path / "chrome-dom")
    assert dom.returncode == 0, dom.stderr[-2000:]
    assert "Paper 1: label propagation" in dom.stdout, "the report's page did not render its categories"
    shot = tmp_path / "report.png"
    result = headless(
        f"--screenshot={shot}", "--window-size=1280,900", report.as_uri(), profile=tmp_path / "chrome-shot"
    )
    assert result.returncode == 0 and shot.stat().st_size > 10_000, result.stderr[-2000:]

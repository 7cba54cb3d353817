"""Tables as standalone HTML pages, so `snakemake --report` (which shows HTML, not CSV) displays them."""

from __future__ import annotations

import html
from pathlib import Path

import pandas as pd

from labelprop.io.atomic import atomic_write_text

STYLE = (
    "body{font-family:sans-serif;margin:1em} table{border-collapse:collapse;font-size:13px}\n"
    "th,td{border:1px solid #bbb;padding:3px 6px;text-align:right} th{background:#eee} "
    "td:first-child,th:first-child{text-align:left}\n"
    "tr:nth-child(even){background:#f7f7f7} p.notes{max-width:60em;color:#333}"
)


def markdown_title_and_notes(markdown: str) -> tuple[str, str]:
    """The `# title` line and the free text after the table of a tables.write_table Markdown file."""
    lines = markdown.splitlines()
    title = lines[0][2:].strip() if lines and lines[0].startswith("# ") else ""
    last_row = max((i for i, line in enumerate(lines) if line.startswith("|")), default=-1)
    notes = "\n".join(lines[last_row + 1 :]).strip()
    return title, notes


def table_html(table: pd.DataFrame, title: str = "", notes: str = "") -> str:
    body = table.to_html(index=False, na_rep="", float_format=lambda v: f"{v:.4g}", border=0)
    head = f"<h2>{html.escape(title)}</h2>" if title else ""
    tail = "".join(f"<p class='notes'>{html.escape(p)}</p>" for p in notes.split("\n\n") if p.strip())
    return (
        f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
        f"<style>{STYLE}</style></head><body>{head}{body}{tail}</body></html>\n"
    )


def write_table_html(csv_path: str | Path, md_path: str | Path, html_path: str | Path) -> None:
    title, notes = markdown_title_and_notes(Path(md_path).read_text())
    atomic_write_text(html_path, table_html(pd.read_csv(csv_path), title, notes))

"""Write result tables twice: CSV for machines, Markdown for people."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from labelprop.io.atomic import atomic_write_text


def write_table(
    frame: pd.DataFrame, csv_path: str | Path, md_path: str | Path, title: str = "", notes: str = ""
) -> None:
    atomic_write_text(csv_path, frame.to_csv(index=False, float_format="%.4g"))
    parts = [f"# {title}\n" if title else "", frame.to_markdown(index=False, floatfmt=".4g"), "\n"]
    if notes:
        parts.append("\n" + notes.strip() + "\n")
    atomic_write_text(md_path, "\n".join(p for p in parts if p))

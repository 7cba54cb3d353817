"""The run's headline numbers in one Markdown page, `results/summary.md`.

Generic over tables: every `tables/<stem>.csv` contributes its summary rows (a row whose label
reads mean, average, total, overall, all (...), per-pixel or per-class), or its first rows when
it has none, so a table a stage adds later shows up without touching this module. Cells are
copied as the CSV spells them (never re-rounded), so the page says exactly what the tables say.
The page also records where the numbers came from: experiment, Hydra overrides, key settings,
thread count and the git commit (and whether the working tree had uncommitted changes).
`labelprop.reporting.docs_block` copies the page into docs/results.md.
"""

from __future__ import annotations

import csv
import re
import subprocess
from dataclasses import dataclass
from pathlib import Path

from labelprop.reporting.machine import machine_markdown

SUMMARY_LABEL = re.compile(r"^(mean|average|overall|total|all|all \(.*\)|per-pixel|per-class)$", re.IGNORECASE)
MAX_ROWS = 8  # a table without summary rows shows at most this many of its rows
MAX_COLUMNS = 12  # wider tables show their first columns; the full table is one link away

# Settings worth a glance next to the numbers (dotted paths into the composed config; missing ones are skipped).
KEY_SETTINGS = (
    "dataset.name",
    "dataset.render.width",
    "dataset.render.height",
    "split.ratio",
    "split.seed",
    "poses.method",
    "superpixels.method",
    "crf.potts",
    "projection.occlusion",
    "optical_flow.flow",
    "segnet.name",
    "segnet.schedule.seeds",
    "segnet.schedule.iterations_small",
    "segnet.schedule.iterations_large",
    "segnet.schedule.equal_iterations",
    "segnet.network.width",
    "segnet.network.height",
    "segmentation.method",
    "mapping.classifier.protocol",
    "mapping.voxel_size",
)


@dataclass
class Headline:
    """The rows and columns of one table that the summary shows, as text."""

    stem: str
    title: str
    columns: list[str]
    rows: list[list[str]]
    total_rows: int
    hidden_columns: int
    summary_rows: bool  # True: the rows are the table's own summary rows


def is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def read_csv_text(path: str | Path) -> tuple[list[str], list[list[str]]]:
    """Header and rows of a CSV as the file spells them."""
    with open(path, newline="") as stream:
        rows = list(csv.reader(stream))
    if not rows:
        raise ValueError(f"{path}: empty table (no header); rerun the rule that writes it")
    header, body = rows[0], rows[1:]
    return header, [row + [""] * (len(header) - len(row)) for row in body]


def markdown_title(md_path: str | Path | None, fallback: str) -> str:
    """The `# title` line the table writer put on top of the Markdown table, else `fallback`."""
    if md_path is not None and Path(md_path).is_file():
        for line in Path(md_path).read_text().splitlines():
            if line.startswith("# "):
                return line[2:].strip()
            if line.strip():
                break
    return fallback


def headline(csv_path: str | Path, md_path: str | Path | None = None) -> Headline:
    """The summary rows of one table (see the module docstring), without empty columns."""
    csv_path = Path(csv_path)
    header, body = read_csv_text(csv_path)
    text_columns = [j for j in range(len(header)) if not all(is_number(r[j]) for r in body if r[j] != "")]
    chosen = [r for r in body if any(SUMMARY_LABEL.match(r[j].strip()) for j in text_columns)]
    summary_rows = bool(chosen)
    if not chosen:
        chosen = body[:MAX_ROWS]
    keep = [j for j in range(len(header)) if any(r[j] != "" for r in chosen)]
    hidden = max(0, len(keep) - MAX_COLUMNS)
    keep = keep[:MAX_COLUMNS]
    return Headline(
        stem=csv_path.stem,
        title=markdown_title(md_path, csv_path.stem),
        columns=[header[j] for j in keep],
        rows=[[r[j] for j in keep] for r in chosen],
        total_rows=len(body),
        hidden_columns=hidden,
        summary_rows=summary_rows,
    )


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def markdown_rows(columns: list[str], rows: list[list[str]]) -> list[str]:
    lines = ["| " + " | ".join(_cell(c) for c in columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(_cell(c) for c in row) + " |" for row in rows]
    return lines


def headline_markdown(item: Headline) -> list[str]:
    which = ("summary row" if item.summary_rows else "row") + ("" if len(item.rows) == 1 else "s")
    shown = f"{len(item.rows)} {which} of {item.total_rows}"
    if item.hidden_columns:
        shown += f", first {len(item.columns)} of {len(item.columns) + item.hidden_columns} non-empty columns"
    if not item.rows:
        return [f"### {item.title}", "", f"`tables/{item.stem}.md` has no rows.", ""]
    return [
        f"### {item.title}",
        "",
        f"`tables/{item.stem}.md` ({shown}):",
        "",
        *markdown_rows(item.columns, item.rows),
        "",
    ]


def git_state(repo: str | Path) -> dict:
    """{'commit': sha or None, 'dirty': bool or None, 'changed': count} of the checkout at `repo`."""

    def git(*args: str) -> str:
        return subprocess.run(
            ["git", "-C", str(repo), *args], capture_output=True, text=True, check=True, timeout=60
        ).stdout

    try:
        commit = git("rev-parse", "HEAD").strip()
        changed = [
            line for line in git("status", "--porcelain", "--untracked-files=normal").splitlines() if line.strip()
        ]
    except (OSError, subprocess.SubprocessError):
        return {"commit": None, "dirty": None, "changed": 0}
    return {"commit": commit, "dirty": bool(changed), "changed": len(changed)}


def setting(config: dict, dotted: str):
    node = config
    for part in dotted.split("."):
        if not isinstance(node, dict) or part not in node:
            raise KeyError(dotted)
        node = node[part]
    return node


def key_settings(config: dict, keys=KEY_SETTINGS) -> dict:
    """The `keys` (dotted paths) that exist in `config`, in order."""
    out = {}
    for key in keys:
        try:
            out[key] = setting(config, key)
        except KeyError:
            continue
    return out


def provenance_markdown(
    experiment: str, overrides: list[str], settings: dict, threads: str | None, git: dict, sequences: list[str]
) -> list[str]:
    if git["commit"] is None:
        source = "not a git checkout (commit unknown)"
    elif git["dirty"]:
        source = f"commit `{git['commit']}` with uncommitted changes ({git['changed']} changed or untracked files)"
    else:
        source = f"commit `{git['commit']}` (clean working tree)"
    override_text = ", ".join(f"`{o}`" for o in overrides) if overrides else "none"
    settings_text = ", ".join(f"`{k}={v}`" for k, v in settings.items())
    thread_text = f"LABELPROP_THREADS={threads}" if threads else "1 per job (LABELPROP_THREADS unset)"
    return [
        f"- experiment: `{experiment}`; sequences: {', '.join(sequences) or 'none'}",
        f"- Hydra overrides: {override_text}",
        f"- settings: {settings_text}",
        f"- threads: {thread_text}",
        f"- code: {source}",
    ]


def summary_markdown(
    tables: list[tuple[str | Path, str | Path | None]],
    experiment: str,
    overrides: list[str],
    settings: dict,
    threads: str | None,
    git: dict,
    sequences: list[str],
    machine: dict | None = None,
) -> str:
    """The whole page; `tables` holds (csv, md) pairs, shown sorted by stem; `machine`
    (labelprop.reporting.machine) says where the numbers were computed."""
    lines = [
        f"## Headline results: experiment `{experiment}`",
        "",
        "Generated from the run's tables by the workflow's `summary` rule (`results/summary.md`); "
        "every number is copied from `results/tables/`.",
        "",
        *provenance_markdown(experiment, overrides, settings, threads, git, sequences),
        *(machine_markdown(machine) if machine else []),
        "",
    ]
    for csv_path, md_path in sorted(tables, key=lambda pair: Path(pair[0]).stem):
        lines += headline_markdown(headline(csv_path, md_path))
    return "\n".join(lines).rstrip("\n") + "\n"

"""Copy a generated page (the run's `results/summary.md`, a reading) into a marked docs block.

    python -m labelprop.reporting.docs_block [--summary results/summary.md] [--readme README.md] [--check]

Numbers in the docs come from the run, never typed: the block between the two markers is
replaced by the summary page (written by the workflow's `summary` rule), everything outside it
is left byte for byte. `--check` changes nothing and exits 1 when the block is out of date.
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

from labelprop.io.atomic import atomic_write_text

BEGIN = "<!-- results:begin -->"
END = "<!-- results:end -->"


def markers(block: str = "results") -> tuple[str, str]:
    """The begin and end marker lines of a named generated block (`results`, `worlds`)."""
    return f"<!-- {block}:begin -->", f"<!-- {block}:end -->"


class DocsBlockError(ValueError):
    """The README's markers or the summary are missing; the message says what to do."""


def block_span(text: str, path: str | Path = "README.md", block: str = "results") -> tuple[int, int]:
    """(start, end) of the text between the markers: just after BEGIN's line, at END's line."""
    BEGIN, END = markers(block)
    if text.count(BEGIN) != 1 or text.count(END) != 1:
        raise DocsBlockError(
            f"{path}: needs exactly one {BEGIN} line and one {END} line (found "
            f"{text.count(BEGIN)} and {text.count(END)}); put them around the results block"
        )
    begin, end = text.index(BEGIN), text.index(END)
    line_end = text.find("\n", begin)
    if not (begin < line_end < end) or text[end - 1] != "\n":
        raise DocsBlockError(f"{path}: {BEGIN} must come before {END}, each marker on a line of its own")
    return line_end + 1, end


def read_block(text: str, path: str | Path = "README.md", block: str = "results") -> str:
    start, end = block_span(text, path, block)
    return text[start:end]


def with_block(text: str, content: str, path: str | Path = "README.md", block: str = "results") -> str:
    """`text` with the named block between its markers replaced by `content` (ending in a newline)."""
    start, end = block_span(text, path, block)
    block = content
    block = block if block.endswith("\n") else block + "\n"
    return text[:start] + block + text[end:]


def read_summary(path: str | Path) -> str:
    path = Path(path)
    if not path.is_file():
        raise DocsBlockError(
            f"{path}: no summary yet; run the workflow first (make reproduce, or make smoke "
            f"for a quick look), it writes results/summary.md"
        )
    return path.read_text()


def replace_block(page: str | Path, content: str, block: str = "results", check: bool = False) -> bool:
    """Write `content` into `page`'s named block; True when the block changed (or, with check,
    would change)."""
    text = Path(page).read_text()
    new = with_block(text, content, page, block)
    if new != text and not check:
        atomic_write_text(page, new)
    return new != text


PROVENANCE = re.compile(
    r"^<!-- generated from the run in (?P<run>\S+)/ at commit (?P<commit>[0-9a-f]+)"
    r"(?P<dirty> with uncommitted changes)? -->$",
    re.M,
)
CODE_LINE = re.compile(r"^- code: commit `(?P<commit>[0-9a-f]+)`(?P<dirty> with uncommitted changes)?", re.M)


def run_provenance(page: str | Path) -> str | None:
    """The line that names the run a generated page came from, and its commit: the run is the
    nearest folder above the page holding the run's summary.md (results/ for
    results/tables/propagation_table2_reading.md), whose code line records the commit. None for
    a page from no run (build/test_suite.md). A block carrying it can be checked against the
    other blocks of its run, so no block is left from an older one."""
    page = Path(page).resolve()
    for folder in list(page.parents)[:3]:
        summary = folder / "summary.md"
        if summary.is_file():
            code = CODE_LINE.search(summary.read_text())
            if code is None:
                return None
            dirty = " with uncommitted changes" if code["dirty"] else ""
            return f"<!-- generated from the run in {folder.name}/ at commit {code['commit']}{dirty} -->"
    return None


def block_runs(text: str) -> list[dict]:
    """Every generated block of a page with the run its provenance line names: dicts with block,
    run and commit (None for a block without the line) and dirty."""
    found = []
    for match in re.finditer(r"^<!-- (\S+):begin -->$", text, re.M):
        name = match.group(1)
        start, end = block_span(text, block=name)
        line = PROVENANCE.search(text[start:end])
        found.append(
            {
                "block": name,
                "run": line["run"] if line else None,
                "commit": line["commit"] if line else None,
                "dirty": bool(line and line["dirty"]),
            }
        )
    return found


def update_readme(summary: str | Path, readme: str | Path, check: bool = False, block: str = "results") -> bool:
    """Write the summary (or another generated page) into `readme`'s named block, after the line
    naming its run and commit (`run_provenance`); True when the block changed (or, with check,
    would change)."""
    provenance = run_provenance(summary)
    content = read_summary(summary)
    return replace_block(readme, f"{provenance}\n{content}" if provenance else content, block, check)


def emit_section(build, out: Path | None, expected: tuple[type[Exception], ...]) -> int:
    """Exit status of a section generator: build() gives the Markdown, written to `out`
    (atomically) or printed; an expected error (a run's table is missing) is one line on
    stderr and status 2."""
    try:
        text = build()
    except expected as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if out:
        atomic_write_text(out, text)
    else:
        sys.stdout.write(text)
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m labelprop.reporting.docs_block", description=__doc__.split("\n\n")[0]
    )
    parser.add_argument("--summary", default="results/summary.md", help="the run's summary page")
    parser.add_argument("--readme", default="README.md", help="the file with the marked block")
    parser.add_argument("--check", action="store_true", help="exit 1 when the block differs from the summary")
    parser.add_argument("--block", default="results", help="which marked block: results (default) or worlds")
    args = parser.parse_args(argv)
    try:
        changed = update_readme(args.summary, args.readme, check=args.check, block=args.block)
    except DocsBlockError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if args.check:
        print(f"{args.readme}: {args.block} block {'differs from' if changed else 'matches'} {args.summary}")
        return 1 if changed else 0
    print(f"{args.readme}: {args.block} block {'updated from' if changed else 'already matches'} {args.summary}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""The code map of docs/development.md: each stage, its rule file, its scripts, the library
packages they call and the config groups the rules read, found in the sources themselves.

    python -m labelprop.reporting.code_map [--root .]            print the table
    python -m labelprop.reporting.code_map --write docs/development.md   replace its code_map block

Read from the code, not typed, so it cannot drift: a stage is a rule file of workflow/rules/,
its scripts are the `script:` entries of its rules, its packages the labelprop packages those
scripts import (the foundation layers every stage stands on left out), and its config groups the
groups its rules read through `CFG[...]` or `stage_params(...)`, directly or through a helper or
global of common.smk, and those a propagation method's groups come from (`method_groups(CFG,
method, ...)`: labelprop.propagation.config_groups.GROUPS_READ, every method's where the method is
not spelled out). tests/test_code_map.py fails when the committed block differs from this.
"""

from __future__ import annotations

import argparse
import ast
import re
import sys
from dataclasses import dataclass
from pathlib import Path

from labelprop.layers import LAYER_LIST, LAYERS
from labelprop.reporting.docs_block import replace_block

SCRIPT = re.compile(r"""script:\s*\n?\s*["']\.\./scripts/(\w+)\.py["']""")
GROUP = re.compile(r"""CFG\[\s*["'](\w+)["']\s*\]|stage_params\(\s*["'](\w+)["']\s*\)""")
DEFINITION = re.compile(r"^def (\w+)\(", re.MULTILINE)
GLOBAL = re.compile(r"^([A-Z_][A-Z0-9_]*(?:\s*,\s*[A-Z_][A-Z0-9_]*)*)\s*=(?!=)(.*(?:\n[ \t)\]}].*)*)", re.MULTILINE)
METHOD_GROUPS = re.compile(r"""\bmethod_groups\(\s*CFG\s*,\s*(?:["'](\w+)["']|(OURS)\b|[^,)]+)""")
FOUNDATION = {name for layer in LAYERS[: LAYERS.index(("io",)) + 1] for name in layer}
COMMON = "common.smk"


@dataclass(frozen=True)
class Stage:
    name: str
    summary: str  # the rule file's first comment sentence
    scripts: tuple[str, ...]
    packages: tuple[str, ...]
    groups: tuple[str, ...]


def groups_read(text: str) -> set[str]:
    return {a or b for a, b in GROUP.findall(text)}


def helper_groups(common: str) -> dict[str, set[str]]:
    """name -> config groups read, for each function common.smk defines."""
    starts = [(m.start(), m.group(1)) for m in DEFINITION.finditer(common)]
    bodies = {}
    for (start, name), (end, _) in zip(starts, [*starts[1:], (len(common), "")]):
        bodies[name] = common[start:end]
    return {name: groups_read(body) for name, body in bodies.items()}


def global_groups(common: str) -> dict[str, set[str]]:
    """name -> config groups read, for each upper-case global common.smk assigns."""
    found = {}
    for match in GLOBAL.finditer(common):
        for name in match.group(1).split(","):
            found[name.strip()] = groups_read(match.group(2))
    return found


def propagation_constant(root: Path, module: str, name: str):
    """A constant of labelprop.propagation.<module>, read from its source: the code map sits below
    propagation in the layers, so it reads the value instead of importing it (None: no such file)."""
    source = root / "src" / "labelprop" / "propagation" / f"{module}.py"
    if not source.exists():
        return None
    tree = ast.parse(source.read_text(), str(source))
    return next(
        ast.literal_eval(node.value)
        for node in tree.body
        if isinstance(node, ast.Assign) and any(getattr(t, "id", None) == name for t in node.targets)
    )


def groups_read_table(root: Path) -> dict[str, tuple[str, ...]]:
    """labelprop.propagation.config_groups.GROUPS_READ, with OURS (table2_runs: the method every
    consumer reads) standing for its method's groups."""
    table = propagation_constant(root, "config_groups", "GROUPS_READ") or {}
    ours = propagation_constant(root, "table2_runs", "OURS")
    return {**table, "OURS": table[ours]} if ours in table else table


def method_groups_read(table: dict[str, tuple[str, ...]], text: str) -> set[str]:
    """The groups of the propagation methods a rule file passes through method_groups()."""
    calls = [named or ours for named, ours in METHOD_GROUPS.findall(text)]
    if not calls or not table:
        return set()
    methods = set().union(*({m} if m else set(table) for m in calls))
    return {group for method in methods for group in table[method]}


def summary_of(text: str) -> str:
    """The rule file's opening comment, without its leading "stage:" and its asides in
    parentheses, up to the first full stop or semicolon: a line, not a paragraph."""
    lines = []
    for line in text.splitlines():
        if not line.startswith("#"):
            break
        lines.append(line.lstrip("# ").strip())
    words = re.sub(r"^[\w ]+: ", "", " ".join(lines))
    words = re.sub(r" \([^()]*\)", "", words)
    return re.split(r"\. |; ", words)[0].rstrip(".").replace("|", "\\|")


def imported_packages(script: Path) -> set[str]:
    found = set()
    for node in ast.walk(ast.parse(script.read_text(), str(script))):
        names = [a.name for a in node.names] if isinstance(node, ast.Import) else []
        if isinstance(node, ast.ImportFrom) and node.module:
            names = [node.module]
        found |= {n.split(".")[1] for n in names if n.startswith("labelprop.")}
    return found - FOUNDATION


def stages(root: Path) -> list[Stage]:
    rules = root / "workflow" / "rules"
    common = (rules / COMMON).read_text()
    helpers, constants, methods = helper_groups(common), global_groups(common), groups_read_table(root)
    result = []
    for path in sorted(rules.glob("*.smk")):
        if path.name == COMMON:
            continue
        text = path.read_text()
        scripts = tuple(sorted(set(SCRIPT.findall(text))))
        packages = set().union(*(imported_packages(root / "workflow" / "scripts" / f"{s}.py") for s in scripts))
        groups = groups_read(text).union(
            *(found for name, found in helpers.items() if re.search(rf"\b{name}\(", text)),
            *(found for name, found in constants.items() if re.search(rf"\b{name}\b", text)),
            method_groups_read(methods, text),
        )
        result.append(Stage(path.stem, summary_of(text), scripts, tuple(sorted(packages)), tuple(sorted(groups))))
    return result


def layer_list() -> str:
    """The library's layers, top first (labelprop.layers), numbered as the layer test names them."""
    lines = []
    for index, layer in reversed(list(enumerate(LAYER_LIST))):
        names = ", ".join(f"`{name}`" for name in layer.names)
        lines.append(f"- layer {index}, {names}: {layer.holds}")
    return "\n".join(lines) + "\n"


def code_map(root: Path) -> str:
    """The stages' table, one row a stage, then the library's layers."""
    rows = [
        "| stage | what it makes | rule file | scripts (workflow/scripts/) | library (labelprop.) | config groups |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for stage in stages(root):
        rows.append(
            f"| {stage.name} | {stage.summary} | `workflow/rules/{stage.name}.smk` | "
            f"{', '.join(f'`{s}`' for s in stage.scripts) or '-'} | "
            f"{', '.join(f'`{p}`' for p in stage.packages) or '-'} | "
            f"{', '.join(f'`{g}`' for g in stage.groups) or '-'} |"
        )
    intro = (
        "\nThe library's layers, top first: a module imports only from layers below its own "
        "(`src/labelprop/layers.py`, checked by tests/test_layers.py).\n\n"
    )
    return "\n".join(rows) + "\n" + intro + layer_list()


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m labelprop.reporting.code_map", description=__doc__)
    parser.add_argument("--root", type=Path, default=Path("."), help="the project checkout (default: here)")
    parser.add_argument("--write", type=Path, default=None, help="a page whose code_map block to replace")
    args = parser.parse_args(argv)
    table = code_map(args.root)
    if args.write is None:
        sys.stdout.write(table)
    else:
        replace_block(args.write, table, "code_map")
    return 0


if __name__ == "__main__":
    sys.exit(main())

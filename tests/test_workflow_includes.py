"""The rule files stand on common.smk alone: the workflow plans the same jobs whatever order the
Snakefile includes them in, and no rule file defines a global that another one reads."""

from __future__ import annotations

import random
import re
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
RULES = REPO / "workflow" / "rules"
COMMON = "common.smk"
INCLUDE = re.compile(r'^include: "workflow/rules/(\w+\.smk)"[^\n]*\n', re.M)
SMOKE = ["--config", 'overrides=["experiment=smoke"]']


def snakefile_including(order: list[str]) -> str:
    """The Snakefile with its rule files included in `order`, after common.smk."""
    text = (REPO / "Snakefile").read_text()
    first = INCLUDE.search(text)
    assert first and first.group(1) == COMMON, "the Snakefile includes common.smk first"
    lines = "".join(f'include: "workflow/rules/{name}"\n' for name in [COMMON, *order])
    return text[: first.start()] + lines + INCLUDE.sub("", text[first.start() :])


def rule_files_included() -> list[str]:
    names = INCLUDE.findall((REPO / "Snakefile").read_text())
    assert sorted(names) == sorted(p.name for p in RULES.glob("*.smk")), "every rule file is included once"
    return [name for name in names if name != COMMON]


def planned_jobs(stdout: str) -> list[tuple[str, ...]]:
    """Each job of a dry run as its rule and its input, output, log, benchmark, wildcards and
    resources lines (job ids and reasons left out), sorted."""
    jobs, job = [], None
    for line in [*stdout.splitlines(), ""]:
        if match := re.match(r"^(?:local)?rule (\w+):$", line):
            job = [match.group(1)]
        elif job is not None and line.startswith("    "):
            if not line.strip().startswith(("jobid:", "reason:")):
                job.append(line.strip())
        elif job is not None:
            jobs.append(tuple(job))
            job = None
    return sorted(jobs)


def flow_with_order(root: Path, order: list[str]) -> Path:
    """A folder whose Snakefile includes the rule files in `order`, beside the project's config/,
    workflow/ and src/ (the Snakefile finds them through its own folder)."""
    root.mkdir()
    for name in ("config", "workflow", "src"):
        (root / name).symlink_to(REPO / name, target_is_directory=True)
    (root / "Snakefile").write_text(snakefile_including(order))
    return root


@pytest.mark.workflow
def test_every_include_order_plans_the_same_jobs(tmp_path):
    order = rule_files_included()
    shuffled = order[:]
    random.Random(32).shuffle(shuffled)
    orders = {"as written": order, "reversed": order[::-1], "shuffled": shuffled}
    runs = {}
    for label, names in orders.items():
        flow = flow_with_order(tmp_path / label.replace(" ", "_"), names)
        command = [sys.executable, "-m", "snakemake", "-s", str(flow / "Snakefile"), "--directory", str(flow)]
        runs[label] = subprocess.Popen(
            [*command, "-n", "--nolock", "-c1", "all", *SMOKE],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
    plans = {}
    for label, process in runs.items():
        stdout, stderr = process.communicate(timeout=600)
        assert process.returncode == 0, f"{label}: {orders[label]}\n{stderr[-3000:]}"
        plans[label] = planned_jobs(stdout)
    assert len(plans["as written"]) > 50 and any(job[0] == "propagation_table2" for job in plans["as written"])
    for label in ("reversed", "shuffled"):
        assert plans[label] == plans["as written"], f"{label} order {orders[label]} plans other jobs"


def code(text: str) -> str:
    """The text without its comments (a `#` inside a string cuts a line short: a use it holds is
    missed, never invented)."""
    return "\n".join(line.split("#", 1)[0] for line in text.splitlines())


def top_level_names(text: str) -> tuple[set[str], set[str]]:
    """(upper-case globals assigned, functions defined or imported) at the top level of a file."""
    targets = re.findall(r"^([A-Z_][A-Z0-9_]*(?:\s*,\s*[A-Z_][A-Z0-9_]*)*)\s*=(?!=)", text, re.M)
    constants = {name.strip() for target in targets for name in target.split(",")}
    functions = set(re.findall(r"^def (\w+)\(", text, re.M))
    for names in re.findall(r"^from \S+ import \(?([^()\n]+)\)?$", text, re.M):
        imported = {name.split(" as ")[-1].strip() for name in names.split(",")}
        constants |= {n for n in imported if n.isupper()}
        functions |= {n for n in imported if not n.isupper()}
    return constants, functions


def own_names(text: str) -> set[str]:
    """Every name a file defines or imports itself, at any depth (an import's own name too)."""
    names = set(re.findall(r"^\s*def (\w+)\(", text, re.M)) | set(re.findall(r"^\s*(\w+)\s*=(?!=)", text, re.M))
    for imported in re.findall(r"^\s*from \S+ import \(?([^()\n]+)\)?$", text, re.M):
        names |= {part.strip() for name in imported.split(",") for part in name.split(" as ")}
    return names


def test_no_rule_file_reads_a_global_of_another_rule_file():
    """Globals and helpers that several rule files read live in common.smk (or each file imports
    them itself); what a rule file defines, only it reads."""
    files = {p.name: code(p.read_text()) for p in sorted(RULES.glob("*.smk"))}
    borrowed = []
    for name, text in files.items():
        if name == COMMON:
            continue
        constants, functions = top_level_names(text)
        for reader, reader_text in files.items():
            if reader == name:
                continue
            own = own_names(reader_text) | (set() if reader == COMMON else own_names(files[COMMON]))
            borrowed += [
                f"{reader} reads {c} of {name}" for c in constants - own if re.search(rf"\b{c}\b", reader_text)
            ]
            borrowed += [
                f"{reader} calls {f}() of {name}" for f in functions - own if re.search(rf"\b{f}\(", reader_text)
            ]
    assert not borrowed, "define these in common.smk: " + "; ".join(sorted(borrowed))


def test_the_snakefile_defines_only_the_composed_config():
    """The Snakefile composes the config, includes the rule files and defines `all`; every other
    global comes from common.smk."""
    text = code((REPO / "Snakefile").read_text())
    assert top_level_names(text)[0] == {"CFG"} and not re.search(r"^def ", text, re.M)


# Planning is what every `snakemake` call does first, dry run or not; the libraries only a job
# needs (torch for SegNet, Open3D for rendering and maps, scikit-learn, numba, SciPy and
# scikit-image for the per-frame work) would add seconds to each call (each `labelprop run` too),
# and each cluster job plans the workflow again before it starts.
JOB_ONLY_LIBRARIES = ("torch", "open3d", "sklearn", "numba", "matplotlib", "scipy", "skimage")
LOADED_AT_EXIT = (
    "import atexit, sys\n"
    "atexit.register(lambda: print('LOADED', sorted({m.split('.')[0] for m in sys.modules})))\n"
    "from snakemake.cli import main\n"
    "main()\n"
)


@pytest.mark.parametrize("experiment", ["smoke", "paper"])
def test_planning_the_workflow_loads_no_library_that_only_jobs_need(tmp_path, experiment):
    result = subprocess.run(
        [sys.executable, "-c", LOADED_AT_EXIT, "-s", str(REPO / "Snakefile"), "--directory", str(tmp_path)]
        + ["-n", "-j1", "all", "--config", f'overrides=["experiment={experiment}"]'],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr[-3000:]
    loaded = set(re.search(r"^LOADED (.*)$", result.stdout, re.M).group(1).strip("[]").replace("'", "").split(", "))
    assert "labelprop" in loaded and "snakemake" in loaded
    assert not loaded & set(JOB_ONLY_LIBRARIES), sorted(loaded & set(JOB_ONLY_LIBRARIES))


def test_a_package_imports_nothing_itself_but_the_frame_store_formats():
    """Importing labelprop.poses.error_table runs labelprop/poses/__init__.py first; were that to
    re-export the odometry, every job reading a trajectory would load Open3D. Only labelprop.io,
    the frame store every job reads, gathers its names, and it loads none of the heavy libraries."""
    import ast

    source = REPO / "src" / "labelprop"
    importing = []
    for init in sorted(source.rglob("__init__.py")):
        package = ".".join(init.relative_to(source.parent).parent.parts)
        if package == "labelprop.io":
            continue
        for node in ast.parse(init.read_text()).body:
            if isinstance(node, (ast.Import, ast.ImportFrom)) and getattr(node, "module", None) != "__future__":
                importing.append(package)
    assert not importing, f"packages that import in __init__.py: {sorted(set(importing))}"
    probe = "import sys, labelprop.io; print(sorted({m.split('.')[0] for m in sys.modules}))"
    loaded = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True).stdout
    heavy = [name for name in (*JOB_ONLY_LIBRARIES, "scipy", "skimage", "pandas", "hydra") if f"'{name}'" in loaded]
    assert not heavy, f"import labelprop.io loads {heavy}"

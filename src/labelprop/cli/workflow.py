"""Run the project's Snakemake workflow for one sequence: the same rules, cache and profile as
`snakemake` by hand, with the sequence's experiment selected by Hydra overrides."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys

from labelprop.cli.project import Project
from labelprop.config.command_line import PLANNED_KEY
from labelprop.config.locations import default_config_dir
from labelprop.errors import InputError

CHECKOUT = default_config_dir().parent


def snakemake_command(
    project: Project, targets, overrides=(), cores: int = 2, extra=(), planned_keyframes=None
) -> list[str]:
    """`planned_keyframes`: the annotated frames a dry run plans the stretches of (PLANNED_KEY)."""
    config = ["overrides=" + json.dumps(project.overrides(overrides))]
    if planned_keyframes is not None:
        config.append(f"{PLANNED_KEY}=" + json.dumps(list(planned_keyframes)))
    targets = [
        os.path.relpath(t, project.workdir) for t in targets
    ]  # rules name their outputs relative to the working folder
    return [
        sys.executable,
        "-m",
        "snakemake",
        "-s",
        str(CHECKOUT / "Snakefile"),
        "--directory",
        str(project.workdir),
        "--workflow-profile",
        str(CHECKOUT / "workflow" / "profiles" / "default"),
        "--cores",
        str(cores),
        *extra,
        "--config",
        *config,
        "--",
        *targets,
    ]


def workflow_stopped(project: Project) -> InputError:
    return InputError(
        project.results / "logs",
        "the workflow stopped (its message is above; each rule's log is in this folder): "
        "fix the input it names and run the same command again",
    )


def run_workflow(project: Project, targets, overrides=(), cores: int = 2, extra=()) -> None:
    """Build `targets` (paths); the workflow's own output streams to the terminal. A failed run is
    an InputError pointing at the logs, since the failing rule's log names the cause."""
    command = snakemake_command(project, targets, overrides, cores, extra)
    if subprocess.run(command).returncode != 0:
        raise workflow_stopped(project)


def planned_jobs(
    project: Project, targets, overrides=(), forced=(), planned_keyframes=None
) -> list[tuple[str, list[str]]]:
    """(rule, outputs) of every job that building `targets` would run, from Snakemake's dry run
    (nothing is run or written): each job it announces, with the outputs it lists.

    `forced` are rules whose jobs are planned as rerun, with every job downstream of them: those
    that read an input the command itself changes before it runs the workflow (the keyframe
    record, when annotations are imported), which Snakemake cannot see changed yet; rules or output
    files. `planned_keyframes`: the annotated frames as the import will leave them."""
    extra = ["--dry-run", *(["--forcerun", *forced] if forced else [])]
    command = snakemake_command(project, targets, overrides, 1, extra, planned_keyframes)
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        print(result.stdout + result.stderr, file=sys.stderr, end="")
        raise workflow_stopped(project)
    return announced_jobs(result.stdout + result.stderr)


def announced_jobs(output: str) -> list[tuple[str, list[str]]]:
    """(rule, outputs) of each job block ("rule NAME:" or "localrule NAME:", then its indented
    fields) of a Snakemake dry run's output, in its order."""
    jobs = []
    for block in re.split(r"\n(?=(?:local)?rule \w+:\n)", output):
        head, _, body = block.partition("\n")
        match = re.fullmatch(r"(?:local)?rule (\w+):", head.strip())
        if not match:
            continue
        fields = dict(re.findall(r"^    (\w+): (.*)$", body, re.MULTILINE))
        outputs = fields.get("output", "")
        jobs.append((match.group(1), outputs.split(", ") if outputs else []))
    return jobs

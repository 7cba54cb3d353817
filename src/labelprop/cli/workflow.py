"""Run the project's Snakemake workflow for one sequence: the same rules, cache and profile as
`snakemake` by hand, with the sequence's experiment selected by Hydra overrides."""

from __future__ import annotations

import json
import os
import subprocess
import sys

from labelprop.cli.project import Project
from labelprop.config.compose import default_config_dir
from labelprop.errors import InputError

CHECKOUT = default_config_dir().parent


def snakemake_command(project: Project, targets, overrides=(), cores: int = 2, extra=()) -> list[str]:
    config = "overrides=" + json.dumps(project.overrides(overrides))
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
        config,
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


def planned_jobs(project: Project, targets, overrides=(), forced=()) -> list[tuple[str, list[str]]]:
    """(rule, outputs) of every job that building `targets` would run, from Snakemake's summary of
    the DAG (nothing is run or written); a job's outputs are consecutive rows of its rule that
    share its log (a job that never ran has none: its rule's consecutive rows).

    `forced` are rules whose jobs are planned as rerun, with every job downstream of them: those
    that read an input the command itself changes before it runs the workflow (the keyframe
    record, when annotations are imported), which Snakemake cannot see changed yet."""
    extra = ["--summary", *(["--forcerun", *forced] if forced else [])]
    result = subprocess.run(snakemake_command(project, targets, overrides, 1, extra), capture_output=True, text=True)
    if result.returncode != 0:
        print(result.stdout + result.stderr, file=sys.stderr, end="")
        raise workflow_stopped(project)
    lines = result.stdout.splitlines()
    header = next((n for n, line in enumerate(lines) if line.startswith("output_file\t")), len(lines))
    jobs, last = [], None
    for row in (line.split("\t") for line in lines[header + 1 :]):
        if len(row) != 6 or row[5] != "update pending":
            last = None
            continue
        output, _, rule, log = row[:4]
        if last == (rule, log):
            jobs[-1][1].append(output)
        else:
            jobs.append((rule, [output]))
        last = (rule, log)
    return jobs

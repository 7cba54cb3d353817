"""Run the project's Snakemake workflow for one sequence: the same rules, cache and profile as
`snakemake` by hand, with the sequence's experiment selected by Hydra overrides."""

from __future__ import annotations

import json
import os
import subprocess
import sys

from labelprop.cli.project import Project
from labelprop.config import default_config_dir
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


def run_workflow(project: Project, targets, overrides=(), cores: int = 2, extra=()) -> None:
    """Build `targets` (paths); the workflow's own output streams to the terminal. A failed run is
    an InputError pointing at the logs, since the failing rule's log names the cause."""
    command = snakemake_command(project, targets, overrides, cores, extra)
    if subprocess.run(command).returncode != 0:
        raise InputError(
            project.results / "logs",
            "the workflow stopped (its message is above; each rule's log is in this folder): "
            "fix the input it names and run the same command again",
        )

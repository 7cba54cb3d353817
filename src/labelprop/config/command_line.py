"""The workflow's command line: `--config 'overrides=[...]'` (Hydra overrides) is its only way in,
beside `planned_keyframes`, which `labelprop run -n` passes to plan a dry run (PLANNED_KEY).

Snakemake hands every `--config key=value` to the workflow as a plain dict; this module checks
that dict and turns it into the composed configuration every rule reads.
"""

from __future__ import annotations

from pathlib import Path

from labelprop.config.compose_cache import cached_compose
from labelprop.config.locations import ConfigError

# The annotated frames a dry run plans for, as the import it has not done would leave them
# (labelprop.cli.run.dry_run): the workflow plans their keyframe stretches instead of the store's.
PLANNED_KEY = "planned_keyframes"


def check_command_line_config(config: dict) -> None:
    """Hydra overrides are the only way in: `--config experiment=smoke` would otherwise be
    ignored without a word (the run would use the default experiment)."""
    overrides = config.get("overrides", [])
    listed = [overrides] if isinstance(overrides, str) else overrides if isinstance(overrides, list) else None
    unknown = [key for key in config if key not in ("overrides", PLANNED_KEY)]
    if unknown:
        suggestion = ",".join(f'"{o}"' for o in [*(listed or []), *(f"{key}={config[key]}" for key in unknown)])
        names = ", ".join(repr(key) for key in unknown)
        raise ConfigError(
            f"unknown --config key{'s' if len(unknown) > 1 else ''} {names}; pass Hydra overrides as "
            f"--config 'overrides=[{suggestion}]' (the --config key this workflow reads, "
            f"beside the {PLANNED_KEY} of `labelprop run -n`)"
        )
    if listed is None or not all(isinstance(o, str) for o in listed):
        raise ConfigError(
            "--config overrides must be a list of Hydra overrides such as "
            f"'overrides=[\"experiment=smoke\"]', found {overrides!r}"
        )


def planned_keyframes(config: dict) -> list[str] | None:
    """The frame ids of `--config planned_keyframes=[...]`, or None when the command line has none."""
    listed = config.get(PLANNED_KEY)
    if listed is None:
        return None
    if not isinstance(listed, list) or not all(isinstance(f, (str, int)) for f in listed):
        raise ConfigError(f"--config {PLANNED_KEY} must be a list of frame ids, found {listed!r}")
    return [str(f) for f in listed]


def command_line_overrides(config: dict) -> list[str]:
    """The Hydra overrides of a checked command line (one override may come as a plain string)."""
    overrides = config.get("overrides", [])
    return [overrides] if isinstance(overrides, str) else list(overrides)


def compose_command_line_config(config: dict, config_dir: str | Path) -> dict:
    """The composed, validated configuration (a plain dict) of Snakemake's `--config` dict."""
    check_command_line_config(config)
    return cached_compose(command_line_overrides(config), config_dir=config_dir)

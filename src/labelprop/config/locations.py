"""Where the shipped config tree is, and the error an invalid configuration raises: what the
command line needs before (and often instead of) composing anything with Hydra."""

from __future__ import annotations

from pathlib import Path


class ConfigError(ValueError):
    """The composed configuration is invalid; the message names the key."""


def default_config_dir() -> Path:
    """config/ of the project checkout this package was installed from."""
    return Path(__file__).resolve().parents[3] / "config"

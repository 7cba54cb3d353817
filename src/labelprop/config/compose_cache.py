"""Composed configurations kept by what they were composed from, so a command that composes the
same configuration again (every `labelprop` command, every `snakemake` start) reads it instead of
running Hydra, about a second each time on 2 cores.

The key is a digest of everything the composition reads: the overrides, every YAML file of the
config tree and of the Hydra search paths the overrides add, the schema and its checks (the
sources of labelprop.config and labelprop.classes), and the Hydra and OmegaConf versions. An
edit of any of them is a new key, so a kept configuration is never stale; an override the key
cannot account for (a search path that is not a folder) composes afresh. The folder is
$LABELPROP_CONFIG_CACHE, else ~/.cache/labelprop/config (XDG_CACHE_HOME respected);
LABELPROP_CONFIG_CACHE=off composes every time.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
from importlib import metadata
from pathlib import Path
from typing import Sequence

from labelprop.config.locations import default_config_dir

CACHE_VARIABLE = "LABELPROP_CONFIG_CACHE"
SEARCHPATH = re.compile(r"^hydra\.searchpath=\[(?P<paths>.*)\]$")
CODE = Path(__file__).resolve().parent  # labelprop/config: the schema and its checks


def cache_folder() -> Path | None:
    setting = os.environ.get(CACHE_VARIABLE, "")
    if setting == "off":
        return None
    if setting:
        return Path(setting)
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "labelprop" / "config"


def search_folders(overrides: Sequence[str]) -> list[Path] | None:
    """The folders the overrides add to Hydra's search path; None when one is not a plain folder."""
    folders = []
    for override in overrides:
        match = SEARCHPATH.match(override)
        if not match:
            continue
        for entry in filter(None, (p.strip().strip("'\"") for p in match["paths"].split(","))):
            if not entry.startswith("file://") or not Path(entry[len("file://") :]).is_dir():
                return None
            folders.append(Path(entry[len("file://") :]))
    return folders


def composition_key(overrides: Sequence[str], config_dir: Path) -> str | None:
    """The digest of everything composing `overrides` over `config_dir` reads; None when the
    overrides name a search path the key cannot read."""
    extra = search_folders(overrides)
    if extra is None:
        return None
    digest = hashlib.sha256(json.dumps(list(overrides)).encode())
    for package in ("hydra-core", "omegaconf"):
        digest.update(f"{package}=={metadata.version(package)}".encode())
    sources = [CODE.parent / "classes.py", *sorted(CODE.glob("*.py"))]
    for root in (config_dir, *extra):
        sources += sorted(p for p in Path(root).rglob("*") if p.suffix in (".yaml", ".yml") and p.is_file())
    for path in sources:
        digest.update(str(path).encode() + b"\0" + path.read_bytes() + b"\0")
    return digest.hexdigest()


def cached_compose(overrides: Sequence[str] = (), config_dir: str | Path | None = None) -> dict:
    """labelprop.config.compose.compose_config, read from the cache where it was composed before."""
    config_dir = Path(config_dir or default_config_dir()).resolve()
    folder = cache_folder()
    key = composition_key(overrides, config_dir) if folder is not None else None
    path = folder / f"{key}.json" if key else None
    if path is not None and path.is_file():
        try:
            return json.loads(path.read_text())
        except (OSError, ValueError):
            pass  # a damaged entry is composed again and rewritten
    from labelprop.config.compose import compose_config

    config = compose_config(overrides, config_dir)
    if path is not None:
        from labelprop.io.atomic import atomic_write_text

        try:
            folder.mkdir(parents=True, exist_ok=True)
            atomic_write_text(path, json.dumps(config))
        except OSError:
            pass  # a cache that cannot be written only costs the composition next time
    return config

"""Shared fixtures: one small synthetic frame store, rendered once per test session."""

from __future__ import annotations

from pathlib import Path

import pytest

from labelprop.config import compose_config
from labelprop.datasets.ingest import ingest_sequence
from labelprop.io import FrameStore

REPO = Path(__file__).resolve().parents[1]
SHARED_DATA = REPO.parent / "shared" / "data"


def smoke_config(*overrides: str) -> dict:
    return compose_config(["experiment=smoke", *overrides])


@pytest.fixture(scope="session")
def synthetic_store(tmp_path_factory) -> FrameStore:
    """A 160x120 synthetic sequence of 10 frames with 4 annotated keyframes (paper 1 classes)."""
    config = smoke_config()
    spec = dict(config["experiment"]["propagation_sequences"][0], frames=10, keyframes=4)
    path = tmp_path_factory.mktemp("store") / spec["name"]
    ingest_sequence(config["dataset"], spec, config["classes"]["propagation"], path, progress=False)
    return FrameStore(path)


@pytest.fixture(scope="session")
def shared_data() -> Path:
    """../shared/data from the project root; tests that need it skip when it is absent."""
    if not SHARED_DATA.is_dir():
        pytest.skip(f"real sample data not found at {SHARED_DATA} (only present on development machines)")
    return SHARED_DATA

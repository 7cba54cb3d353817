"""Composed configurations kept by what they are composed from (labelprop.config.compose_cache):
the same dict as composing, read back without Hydra, and composed afresh after any edit."""

from __future__ import annotations

import shutil

import pytest

import labelprop.config.compose as compose_module
from labelprop.config.compose import compose_config
from labelprop.config.compose_cache import CACHE_VARIABLE, cached_compose, composition_key
from labelprop.config.locations import default_config_dir

SMOKE = ["experiment=smoke", "crf.potts=3.0"]


@pytest.fixture
def cache(tmp_path, monkeypatch):
    folder = tmp_path / "cache"
    monkeypatch.setenv(CACHE_VARIABLE, str(folder))
    return folder


def no_hydra(*args, **kwargs):
    raise AssertionError("composed again instead of read from the cache")


def test_a_kept_configuration_is_the_composed_one_and_is_read_back_without_hydra(cache, monkeypatch):
    fresh = compose_config(SMOKE)
    assert cached_compose(SMOKE) == fresh and len(list(cache.glob("*.json"))) == 1
    monkeypatch.setattr(compose_module, "compose_config", no_hydra)
    assert cached_compose(SMOKE) == fresh
    with pytest.raises(AssertionError, match="composed again"):
        cached_compose([*SMOKE, "crf.potts=4.0"])  # other overrides: another key


def test_an_edited_config_file_is_composed_afresh(cache, tmp_path):
    config_dir = tmp_path / "config"
    shutil.copytree(default_config_dir(), config_dir)
    before = composition_key(SMOKE, config_dir)
    assert cached_compose(SMOKE, config_dir)["crf"]["band_px"] == 3
    crf = config_dir / "crf" / "default.yaml"
    crf.write_text(crf.read_text() + "band_px: 4\n")
    assert composition_key(SMOKE, config_dir) != before
    assert cached_compose(SMOKE, config_dir)["crf"]["band_px"] == 4


def test_search_paths_are_part_of_the_key_and_an_unreadable_one_is_never_kept(cache, tmp_path):
    extra = tmp_path / "own"
    (extra / "experiment").mkdir(parents=True)
    (extra / "experiment" / "mine.yaml").write_text("# @package _global_\ndefaults:\n  - smoke\ncrf:\n  potts: 7.0\n")
    overrides = [f"hydra.searchpath=[file://{extra}]", "experiment=mine"]
    key = composition_key(overrides, default_config_dir())
    assert cached_compose(overrides)["crf"]["potts"] == 7.0
    (extra / "experiment" / "mine.yaml").write_text("# @package _global_\ndefaults:\n  - smoke\ncrf:\n  potts: 8.0\n")
    assert composition_key(overrides, default_config_dir()) != key and cached_compose(overrides)["crf"]["potts"] == 8.0
    assert composition_key(["hydra.searchpath=[pkg://elsewhere]", "experiment=smoke"], default_config_dir()) is None


def test_the_cache_can_be_turned_off(tmp_path, monkeypatch):
    monkeypatch.setenv(CACHE_VARIABLE, "off")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert cached_compose(SMOKE) == compose_config(SMOKE)
    assert not list(tmp_path.rglob("*.json"))

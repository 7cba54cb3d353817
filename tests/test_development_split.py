"""Settings are chosen on the development split, never on the test set: every experiment that
sweeps a setting or draws a robustness curve, and the every-keyframe sweep, reads scenes the
default experiment (whose propagation sequences are the test set) does not, and writes to a
results folder of its own."""

from __future__ import annotations

from pathlib import Path

import pytest

from labelprop.config.compose import compose_config
from labelprop.config.locations import default_config_dir
from labelprop.datasets.generate import sequence_seed
from labelprop.studies import every_keyframe_sweep

EXPERIMENTS = sorted(p.stem for p in (Path(default_config_dir()) / "experiment").glob("*.yaml"))


def scenes(config: dict) -> set[int]:
    """The synthetic scenes an experiment's propagation sequences render (their generator seeds)."""
    seed = config["dataset"]["seed"]
    return {sequence_seed(seed, spec["seed"]) for spec in config["experiment"]["propagation_sequences"]}


def chooses_settings(config: dict) -> bool:
    """An experiment that sweeps a setting or measures a robustness curve."""
    sweeps, robustness = config["experiment"]["sweeps"], config["experiment"]["robustness"]
    return bool(sweeps["potts"] or sweeps["split_ratio"] or any(robustness.values()))


@pytest.fixture(scope="module")
def composed() -> dict[str, dict]:
    """Every experiment's composed configuration, the default's under "default" (about 1 s each)."""
    return {"default": compose_config([]), **{e: compose_config([f"experiment={e}"]) for e in EXPERIMENTS}}


def test_no_sweep_or_robustness_experiment_reads_a_test_sequence(composed):
    test_scenes, test_results = scenes(composed["default"]), composed["default"]["results"]
    choosing = {e for e in EXPERIMENTS if chooses_settings(composed[e])}
    assert {"sweep_potts", "sweep_keyframes", "robustness"} <= choosing  # not empty by accident
    for experiment in sorted(choosing | {every_keyframe_sweep.EXPERIMENT}):
        config = composed[experiment]
        assert not scenes(config) & test_scenes, f"experiment={experiment} reads test sequences"
        assert config["results"] != test_results, f"experiment={experiment} writes into the test run's folder"


def test_the_dev_split_has_the_default_recipes_under_other_seeds(composed):
    """The same eight recipes (names, lengths, keyframes, roles), none of the same scenes."""
    default, dev = composed["default"], composed["dev"]
    shape = [{k: v for k, v in s.items() if k != "seed"} for s in default["experiment"]["propagation_sequences"]]
    assert [{k: v for k, v in s.items() if k != "seed"} for s in dev["experiment"]["propagation_sequences"]] == shape
    assert len(scenes(dev)) == len(shape) and not scenes(dev) & scenes(default)

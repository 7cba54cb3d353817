"""Config composition: groups, overrides, and unknown or mistyped keys failing at once."""

import pytest

from labelprop.config import ConfigError, compose_config


def test_default_config_is_paper_experiment():
    config = compose_config()
    assert config["experiment"]["name"] == "paper"
    assert len(config["experiment"]["propagation_sequences"]) == 8
    assert len(config["experiment"]["mapping_sequences"]) == 4
    roles = [s["role"] for s in config["experiment"]["propagation_sequences"]]
    assert roles == ["train"] * 4 + ["test"] * 4
    assert config["classes"]["propagation"]["name"] == "paper1"
    assert config["classes"]["mapping"]["name"] == "nyu12"


def test_overrides_reach_the_config():
    config = compose_config(["experiment=smoke", "dataset.seed=3", "split.ratio=0.5"])
    assert config["dataset"]["seed"] == 3
    assert config["split"]["ratio"] == 0.5
    assert config["dataset"]["render"]["width"] == 160


@pytest.mark.parametrize(
    "overrides, message",
    [
        (["dataset.sed=3"], "dataset.sed"),
        (["+dataset.sed=3"], "sed"),
        (["experiment=nope"], "experiment/nope"),
        (["split.ratio=1.5"], "split.ratio"),
        (["dataset.seed=abc"], "seed"),
        (["+dataset.render.widht=10"], "widht"),
    ],
)
def test_bad_keys_and_values_fail_naming_the_key(overrides, message):
    with pytest.raises(ConfigError, match=message):
        compose_config(overrides)


def test_mistyped_key_in_a_config_file_fails(tmp_path):
    import shutil

    from labelprop.config import default_config_dir

    config_dir = tmp_path / "config"
    shutil.copytree(default_config_dir(), config_dir)
    path = config_dir / "dataset" / "synthetic.yaml"
    path.write_text(path.read_text() + "anotation_boundary_px: 2\n")
    with pytest.raises(ConfigError, match="anotation_boundary_px"):
        compose_config([], config_dir=config_dir)

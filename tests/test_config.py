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


def test_a_methods_groups_arrive_whole_frozen_and_with_its_variants_values():
    """method_groups passes exactly the groups GROUPS_READ names, with the values a variant name
    carries written into them; the library gets frozen schema dataclasses."""
    import dataclasses

    from labelprop.config.propagation import CrfConfig, OpticalFlowConfig
    from labelprop.propagation.config_groups import GROUPS_READ, method_groups, method_settings

    config = compose_config(["crf.band_px=7", "optical_flow.dis_preset=fast"])
    groups = method_groups(config, "optical_flow", {"flow": "farneback", "potts": 4.0, "superpixels": "planes"})
    assert set(groups) == set(GROUPS_READ["optical_flow"]) == {"crf", "optical_flow"}
    assert groups["crf"] == {**config["crf"], "potts": 4.0} and groups["crf"]["band_px"] == 7
    assert groups["optical_flow"]["flow"] == "farneback" and groups["optical_flow"]["dis_preset"] == "fast"
    assert config["crf"]["potts"] == 2.5, "the composed config itself is not changed"
    votes = method_settings(config, "projection_votes", {"potts": 0.0, "occlusion": "zbuffer"})
    assert votes.crf is None and votes.projection.occlusion == "zbuffer"  # votes read no CRF
    flow = method_settings(config, "optical_flow")
    assert isinstance(flow.crf, CrfConfig) and isinstance(flow.optical_flow, OpticalFlowConfig)
    assert flow.optical_flow.farneback.levels == config["optical_flow"]["farneback"]["levels"]
    with pytest.raises(dataclasses.FrozenInstanceError):
        flow.crf.potts = 1.0
    assert flow.groups() == {"crf": config["crf"], "optical_flow": config["optical_flow"]}


def test_a_group_dict_with_a_key_the_schema_lacks_is_refused():
    from labelprop.config.propagation import CrfConfig
    from labelprop.config.structured import StructuredConfigError, structured

    assert structured(CrfConfig, {"potts": 1.0}) == CrfConfig(potts=1.0)
    with pytest.raises(StructuredConfigError, match=r"crf: no such key\(s\) \['pots'\]"):
        structured(CrfConfig, {"pots": 1.0}, "crf")


@pytest.mark.parametrize(
    "old, new",
    [
        ("propagation.potts", "crf.potts"),
        ("propagation.occlusion", "projection.occlusion"),
        ("propagation.refined.contrast", "projection_refined.contrast"),
        ("propagation.optical_flow.farneback.levels", "optical_flow.farneback.levels"),
        ("segnet.seeds", "segnet.schedule.seeds"),
        ("segnet.eval_batch_size", "segnet.evaluation.batch_size"),
        ("poses.icp.method", "odometry.icp.method"),
        ("poses.rgbd_scale", "odometry.rgbd.scale"),
        ("segmentation.level_curve", "experiment.level_curve"),
    ],
)
def test_a_key_of_the_former_propagation_group_is_refused_with_its_new_name(old, new):
    with pytest.raises(ConfigError, match=f"{old} moved to {new}; write {new} instead"):
        compose_config([f"{old}=1"])

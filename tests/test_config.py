"""Config composition: groups, overrides, and unknown or mistyped keys failing at once."""

import pytest

from labelprop.config.compose import ConfigError, compose_config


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
    ],
)
def test_bad_keys_and_values_fail_naming_the_key(overrides, message):
    with pytest.raises(ConfigError, match=message):
        compose_config(overrides)


def test_a_mistyped_render_setting_fails_before_any_job_naming_it():
    """dataset.render is the renderer's own dict: datasets.synthetic checks it right after
    composing (the workflow and the labelprop command call check_synthetic_config)."""
    from labelprop.datasets.synthetic.settings import check_synthetic_config

    config = compose_config(["+dataset.render.widht=10"])
    with pytest.raises(ConfigError, match="dataset.render: unknown synthetic setting.*'widht'"):
        check_synthetic_config(config)
    check_synthetic_config(compose_config([]))  # the shipped config renders


def test_mistyped_key_in_a_config_file_fails(tmp_path):
    import shutil

    from labelprop.config.compose import default_config_dir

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
    assert set(groups) == set(GROUPS_READ["optical_flow"]) == {"crf", "optical_flow", "evidence"}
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
    assert flow.groups() == {
        "crf": config["crf"],
        "optical_flow": config["optical_flow"],
        "evidence": config["evidence"],
    }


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
        ("experiment.sweeps.keyframe_ratio", "experiment.sweeps.split_ratio"),
        ("experiment.robustness.keyframe_ratio", "experiment.robustness.split_ratio"),
    ],
)
def test_a_key_of_the_former_propagation_group_is_refused_with_its_new_name(old, new):
    with pytest.raises(ConfigError, match=f"{old} moved to {new}; write {new} instead"):
        compose_config([f"{old}=1"])


def test_a_renamed_key_in_an_experiment_file_is_refused_with_its_new_name(tmp_path):
    import shutil

    from labelprop.config.compose import default_config_dir

    config_dir = tmp_path / "config"
    shutil.copytree(default_config_dir(), config_dir)
    path = config_dir / "experiment" / "sweep_keyframes.yaml"
    path.write_text(path.read_text().replace("split_ratio:", "keyframe_ratio:"))
    message = "experiment.sweeps.keyframe_ratio moved to experiment.sweeps.split_ratio"
    with pytest.raises(ConfigError, match=message):
        compose_config(["experiment=sweep_keyframes"], config_dir=config_dir)


@pytest.mark.parametrize(
    "override, message",
    [
        ("crf.potts=-1", r"crf.potts: must be >= 0, found -1.0"),
        ("crf.potts=nan", r"crf.potts: must be >= 0, found nan"),
        ("split.ratio=0", r"split.ratio: must be in \(0, 1\)"),
        ("split.ratio=1.0", r"split.ratio: must be in \(0, 1\)"),
        ("propagation.frame_every=0", r"propagation.frame_every: must be >= 1"),
        ("crf.max_cycles=0", r"crf.max_cycles: must be >= 1"),
        ("experiment.sweeps.potts=[1.0,-2.0]", r"experiment.sweeps.potts\[1\]: must be >= 0, found -2.0"),
        ("experiment.sweeps.split_ratio=[0.5,1.5]", r"experiment.sweeps.split_ratio\[1\]: must be in \(0, 1\)"),
        ("experiment.robustness.shift_px=[-2]", r"experiment.robustness.shift_px\[0\]: must be >= 0"),
        ("segnet.schedule.seeds=[0,-1]", r"segnet.schedule.seeds\[1\]: must be >= 0"),
        ("mapping.crf.probability_floor=0", r"mapping.crf.probability_floor: must be in \(0, 1\)"),
        ("dataset.annotation.skip_small=1.5", r"dataset.annotation.skip_small: must be in \[0, 1\]"),
        ("experiment=smoke", None),
    ],
)
def test_a_number_outside_its_range_is_refused_naming_the_key(override, message):
    if message is None:  # a sequence spec inside a list is checked too
        override = "experiment.propagation_sequences.0.frames=0"
        with pytest.raises(ConfigError, match=r"experiment.propagation_sequences\[0\].frames: must be >= 1"):
            compose_config(["experiment=smoke", override])
        return
    with pytest.raises(ConfigError, match=message):
        compose_config([override])


@pytest.mark.parametrize("potts", ["0", "1e-5", "1e9"])
def test_tiny_and_huge_potts_weights_compose(potts):
    assert compose_config([f"crf.potts={potts}"])["crf"]["potts"] == float(potts)


def test_a_config_file_sets_only_what_its_option_changes():
    """The schema dataclasses hold every default: no group file under config/ repeats one (the
    experiments and class sets are data; dataset.render is a free dict the schema has no defaults for)."""
    import dataclasses

    import yaml

    from labelprop.config.compose import default_config_dir
    from labelprop.config.schema import Config

    defaults = dataclasses.asdict(Config())

    def repeated(node, schema, key):
        if isinstance(node, dict) and isinstance(schema, dict):
            for name, value in node.items():
                if name in schema and name != "defaults":
                    yield from repeated(value, schema[name], f"{key}.{name}" if key else name)
        elif node == schema and isinstance(node, bool) == isinstance(schema, bool):
            yield key

    root = default_config_dir()
    found = []
    for path in [root / "config.yaml", *sorted(root.glob("*/*.yaml"))]:
        group = path.parent.name
        if group in ("experiment", "classes"):
            continue
        data = yaml.safe_load(path.read_text()) or {}
        schema = defaults if path.name == "config.yaml" else defaults[group]
        found += [f"{path.relative_to(root)}: {key}" for key in repeated(data, schema, "")]
    assert not found, f"these repeat the schema's default (drop them from the file): {found}"

"""Compose the Hydra config tree under config/ and validate it against the schema."""

from __future__ import annotations

import dataclasses
import difflib
import re
import typing
from pathlib import Path
from typing import Sequence

from hydra import compose, initialize_config_dir
from hydra.core.config_store import ConfigStore
from hydra.errors import HydraException
from omegaconf import OmegaConf
from omegaconf.errors import ConfigAttributeError, ConfigKeyError, OmegaConfBaseException, ValidationError

from labelprop.classes import ClassSet
from labelprop.config.bounds import violations
from labelprop.config.locations import ConfigError, default_config_dir
from labelprop.config.schema import Config
from labelprop.config.structured import writable_schema
from labelprop.errors import InputError

SCHEMA_NAME = "labelprop_schema"  # config.yaml's defaults list starts from it

MOVED_KEYS = {
    **{f"propagation.{key}": f"crf.{key}" for key in ("potts", "no_evidence", "max_cycles", "band_px")},
    **{
        f"propagation.{key}": f"projection.{key}"
        for key in ("occlusion", "depth_tolerance_m", "depth_tolerance_rel", "accept_missing_depth")
    },
    "propagation.refined": "projection_refined",
    "propagation.optical_flow": "optical_flow",
    **{
        f"segnet.{key}": f"segnet.{group}.{key}"
        for group, keys in {
            "network": ("widths", "convs", "width", "height"),
            "training": (
                *("batch_size", "optimizer", "lr", "lr_schedule", "lr_power", "momentum", "weight_decay"),
                *("hflip", "class_balancing", "checkpoint_every", "cache_images"),
            ),
            "schedule": ("iterations_small", "iterations_large", "equal_iterations", "seeds", "trainsets"),
            "sets": ("prop_small_seed", "prop_large_every"),
            "compute": ("device", "num_threads"),
            "resources": ("train_mem_mb", "train_runtime_min"),
        }.items()
        for key in keys
    },
    "segnet.eval_batch_size": "segnet.evaluation.batch_size",
    **{
        f"poses.{key}": f"odometry.{key}"
        for key in (
            *("anchor", "min_depth_m", "max_depth_m", "min_valid_depth", "identical_threshold"),
            *("max_translation_m", "max_rotation_deg", "keyframe_min_inliers", "keyframe_max_gap"),
            *("features", "ransac", "icp"),
        )
    },
    "poses.rgbd_max_depth_diff_m": "odometry.rgbd.max_depth_diff_m",
    "poses.rgbd_scale": "odometry.rgbd.scale",
    "segmentation.level_curve": "experiment.level_curve",
    "experiment.sweeps.keyframe_ratio": "experiment.sweeps.split_ratio",
    "experiment.robustness.keyframe_ratio": "experiment.robustness.split_ratio",
}
"""Keys that moved when the groups were split by the jobs that read them (the one `propagation`
group; segnet's flat keys; the pose estimation knobs of `poses`; a target switch) or were renamed
to the one name of their concept (a sweep or curve of split ratios is `split_ratio`, as split.ratio)
-> where they live now, so an old override or experiment file is told where its key went."""


def moved_key(key: str) -> str | None:
    """Where `key` lives now, if it is one of MOVED_KEYS or under one of them."""
    for old, new in MOVED_KEYS.items():
        if key == old or key.startswith(old + "."):
            return new + key[len(old) :]
    return None


def moved_message(key: str) -> str | None:
    """'<key> moved to <new>; write <new> instead' for a moved key, else None."""
    new = moved_key(key)
    return f"{key} moved to {new}; write {new} instead" if new else None


def register_schema() -> None:
    """Make the structured schema the base of the defaults list, so every key it defines exists
    in the composed config (an override can set any of them) and every file is checked against it."""
    ConfigStore.instance().store(name=SCHEMA_NAME, node=writable_schema(Config))


def compose_config(overrides: Sequence[str] = (), config_dir: str | Path | None = None) -> dict:
    """Return the validated configuration as a plain, resolved dict."""
    config_dir = Path(config_dir or default_config_dir()).resolve()
    for override in overrides:
        key = override.split("=", 1)[0].lstrip("+~")
        if message := moved_message(key):
            raise ConfigError(f"override {override!r}: {message}")
    register_schema()
    try:
        with initialize_config_dir(config_dir=str(config_dir), version_base="1.3", job_name="labelprop"):
            composed = compose(config_name="config", overrides=list(overrides), return_hydra_config=True)
        # re-check as plain data: a `+key` override may add a key the schema does not have
        data = OmegaConf.to_container(composed, resolve=False)
        choices = data.pop("hydra")["runtime"]["choices"]
        merged = OmegaConf.merge(writable_schema(Config), OmegaConf.create(data))
        config = OmegaConf.to_container(merged, resolve=True, throw_on_missing=True)
    except (HydraException, OmegaConfBaseException) as exc:
        reason = explain(exc)
        detail = f"{reason}\n({exc})" if reason else str(exc)
        raise ConfigError(
            f"invalid configuration (config dir {config_dir}, overrides {list(overrides)}):\n{detail}"
        ) from exc
    check_ranges(config)
    check_config(config)
    check_class_sets(
        config,
        {
            which: config_dir / "classes" / f"{choices[f'classes@classes.{which}']}.yaml"
            for which in config["classes"]
            if f"classes@classes.{which}" in choices
        },
    )
    return config


def _schema_type(owner, key) -> str | None:
    """The annotated type of field `key` of schema dataclass `owner`, as it reads in the schema."""
    if not (isinstance(owner, type) and dataclasses.is_dataclass(owner)):
        return None
    hint = typing.get_type_hints(owner).get(str(key))
    if hint is None:
        return None
    return getattr(hint, "__name__", None) if not typing.get_args(hint) else str(hint).replace("typing.", "")


def explain(exc: BaseException) -> str | None:
    """One line naming the key for the mistakes an override makes most: a value of the wrong
    type ('crf.potts: expected float, found 'abc' (str)'), a key that moved to another group
    (with its new name) and a misspelt key (with the schema's nearest keys). Hydra itself
    reports 'Error merging override' or suggests appending the key; what is wrong sits in the
    OmegaConf error it wraps."""
    while exc is not None and not getattr(exc, "full_key", None):
        exc = exc.__cause__ or exc.__context__
    if isinstance(exc, ValidationError):
        expected = _schema_type(exc.object_type, exc.key)
        if expected is None:
            match = re.search(r"converted to (\w+)", exc.msg or "")
            expected = match.group(1).lower() if match else "the type the schema declares"
        return (
            f"{exc.full_key}: expected {expected}, found {exc.value!r} ({type(exc.value).__name__}); "
            f"give {exc.full_key} a value of type {expected}"
        )
    if isinstance(exc, (ConfigKeyError, ConfigAttributeError)) and (message := moved_message(exc.full_key)):
        return message
    if isinstance(exc, (ConfigKeyError, ConfigAttributeError)) and dataclasses.is_dataclass(exc.object_type):
        fields = [f.name for f in dataclasses.fields(exc.object_type)]
        parent = exc.full_key.rpartition(".")[0]
        close = [f"{parent}.{f}" if parent else f for f in difflib.get_close_matches(str(exc.key), fields, n=3)]
        hint = f"did you mean {' or '.join(close)}? " if close else ""
        return f"{exc.full_key}: no such key in the schema ({exc.object_type.__name__}); {hint}fix the key's spelling"
    return None


def check_class_sets(config: dict, files: dict) -> None:
    """Each class set must build (unique class names, each raw name under one class); the
    error names the config/classes/ file it came from."""
    for which, class_set in config["classes"].items():
        try:
            ClassSet.from_dict(class_set, where=files.get(which))
        except InputError as exc:
            raise ConfigError(f"classes.{which}: {exc}") from exc


def check_ranges(config: dict) -> None:
    """Every number within the range its schema field declares (labelprop.config.bounds)."""
    found = list(violations(Config, config))
    if len(found) == 1:
        raise ConfigError(found[0])
    if found:
        raise ConfigError(f"{len(found)} values out of range:\n" + "\n".join(found))


def check_config(config: dict) -> None:
    """Checks across keys that the schema's per-field ranges cannot express: unique names,
    divisible frame strides, paths a protocol needs."""
    experiment = config["experiment"]
    names = [s["name"] for s in experiment["propagation_sequences"] + experiment["mapping_sequences"]]
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise ConfigError(f"experiment.{experiment['name']}: sequence names must be unique, repeated: {duplicates}")
    for spec in experiment["propagation_sequences"]:
        if spec["role"] not in ("train", "test", "validation"):
            raise ConfigError(
                f"experiment sequence {spec['name']}: role must be train, test or validation, found {spec['role']!r}"
            )
    validation = [s["name"] for s in experiment["propagation_sequences"] if s["role"] == "validation"]
    if config["segnet"]["stopping"]["validate_every"] is not None and not validation:
        raise ConfigError(
            f"experiment.{experiment['name']}: segnet.stopping.validate_every needs a propagation sequence of "
            "role validation, whose annotated frames decide when training stops"
        )
    if config["segnet"]["schedule"]["trainsets"] and not config["segnet"]["schedule"]["seeds"]:
        raise ConfigError("segnet.schedule.seeds is empty: Table III needs at least one seed per training set")
    every, large = config["propagation"]["frame_every"], config["segnet"]["sets"]["prop_large_every"]
    if large % every:
        raise ConfigError(
            f"propagation.frame_every={every} must divide segnet.sets.prop_large_every={large}: "
            "Prop-large trains on every prop_large_every-th frame, which projection must have labelled"
        )
    score = config["propagation"]["score_every"]
    if score % every:
        raise ConfigError(
            f"propagation.score_every={score} must be a multiple of propagation.frame_every={every}: "
            "Table II scores every method on frames the default projection run has labelled"
        )
    classifier = config["mapping"]["classifier"]
    if classifier["protocol"] == "nyu_labelled":
        unset = [key for key in ("nyu_labelled_mat", "nyu_splits_mat") if not classifier[key]]
        if unset:
            raise ConfigError(
                f"mapping.classifier.protocol=nyu_labelled needs mapping.classifier.{' and '.join(unset)} "
                "(paths of nyu_depth_v2_labeled.mat and splits.mat)"
            )
    for which, class_set in config["classes"].items():
        if len(class_set["classes"]) < 2:
            raise ConfigError(f"classes.{which} ({class_set['name']}) needs unknown plus at least one class")

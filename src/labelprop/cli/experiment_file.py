"""The experiment file `labelprop ingest` writes for one's own sequence (a Hydra experiment in a
search path of its own, so config/ stays as the project ships it), and the user's own class set
beside it."""

from __future__ import annotations

from pathlib import Path

import yaml

from labelprop.classes import ClassSet
from labelprop.cli.project import NAME, Project
from labelprop.config.locations import default_config_dir
from labelprop.errors import InputError
from labelprop.io import atomic_write_text

# Formats whose own object names (SUN3D's polygons, NYU's labels) go through dataset.unknown_names
# as well: their many unmapped names keep the schema's warning. In every other format each name is
# one the user typed in LabelMe, so a name outside the class set is a mistake that stops the run.
OWN_OBJECT_NAMES = ("sun3d", "nyu")

CLASS_SET_HEADER = "# Copied from {origin} by `labelprop ingest --classes`; edit it freely, or ingest again.\n"

HEADER = """# @package _global_
# Written by `labelprop ingest`; edit it freely (it is an ordinary experiment file):
#   labelprop run {name} <overrides>   or   snakemake ... --config 'overrides=["hydra.searchpath=[file://{config_dir}]","experiment={name}"]'
"""


def write_experiment(
    project: Project,
    dataset: str,
    estimate_poses: bool,
    dataset_options: dict,
    frames: int | None,
    classes: str = "paper1",
) -> None:
    """One labelled sequence read from results/sources/<name>; every annotated frame propagates
    (split.ratio just under 1) and every frame is labelled and scored (frame_every, score_every 1)."""
    body = {
        "defaults": [
            {"override /dataset": dataset},
            {"override /poses": "odometry" if estimate_poses else "gt"},
            {"override /classes@classes.propagation": classes},
        ],
        "experiment": {
            "name": project.name,
            "mapping_sequences": [],
            "propagation_sequences": [{"name": project.name, "role": "train", "frames": frames}],
        },
        "dataset": {
            "root": str(project.source_link.parent),
            **({} if dataset in OWN_OBJECT_NAMES else {"unknown_names": "error"}),
            **dataset_options,
        },
        "split": {"ratio": 0.999},
        "propagation": {"frame_every": 1, "score_every": 1},
        "segnet": {"sets": {"prop_large_every": 1}},
    }
    text = HEADER.format(name=project.name, config_dir=project.config_dir) + yaml.safe_dump(body, sort_keys=False)
    atomic_write_text(project.experiment_file, text)


def class_set_choice(project: Project, value: str) -> tuple[str, dict | None]:
    """`--classes VALUE`: (the class set's name, its YAML data when it is the user's own file to
    copy into the project); checked before ingest writes anything. VALUE names a set of
    config/classes/, one an earlier ingest copied into results/config/classes/, or a YAML file."""
    shipped = default_config_dir() / "classes"
    path = Path(value)
    if path.suffix not in (".yaml", ".yml") and not path.is_file():
        if (shipped / f"{value}.yaml").is_file() or project.class_set_file(value).is_file():
            return value, None
        names = ", ".join(sorted(p.stem for p in shipped.glob("*.yaml")))
        raise InputError(
            None, f"--classes {value}: no class set of that name ({names}): name one of them or give a YAML file"
        )
    if not path.is_file():
        raise InputError(
            path, f"class set file is missing: give --classes a YAML file laid out as {shipped}/paper1.yaml"
        )
    try:
        data = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as exc:
        raise InputError(path, f"not a readable YAML file ({exc})") from exc
    if not isinstance(data, dict) or not isinstance(data.get("classes"), list):
        raise InputError(path, f"a class set file needs a 'classes' list, as {shipped}/paper1.yaml has")
    data = {"name": str(data.get("name") or path.stem), **{k: v for k, v in data.items() if k != "name"}}
    name = data["name"]
    if not NAME.match(name):
        raise InputError(path, f"class set name {name!r} may hold only letters, digits, '_' and '-'")
    if (shipped / f"{name}.yaml").is_file():
        if (shipped / f"{name}.yaml").resolve() == path.resolve():
            return name, None
        raise InputError(path, f"class set name {name!r} is one the project ships: give yours another name")
    try:
        ClassSet.from_dict(data, where=path)  # unique class names, each raw name under one class
    except InputError:
        raise
    except (KeyError, TypeError, ValueError) as exc:
        raise InputError(path, f"every class needs a name and a color [r, g, b] ({exc!r})") from exc
    return name, data


def write_class_set(project: Project, data: dict, origin: Path) -> None:
    path = project.class_set_file(data["name"])
    atomic_write_text(path, CLASS_SET_HEADER.format(origin=origin) + yaml.safe_dump(data, sort_keys=False))

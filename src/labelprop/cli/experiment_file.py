"""The experiment file `labelprop ingest` writes for one's own sequence (a Hydra experiment in a
search path of its own, so config/ stays as the project ships it)."""

from __future__ import annotations

import yaml

from labelprop.cli.project import Project
from labelprop.io import atomic_write_text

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
        "dataset": {"root": str(project.source_link.parent), **dataset_options},
        "split": {"ratio": 0.999},
        "propagation": {"frame_every": 1, "score_every": 1},
        "segnet": {"sets": {"prop_large_every": 1}},
    }
    text = HEADER.format(name=project.name, config_dir=project.config_dir) + yaml.safe_dump(body, sort_keys=False)
    project.experiment_file.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_text(project.experiment_file, text)

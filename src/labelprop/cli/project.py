"""Where everything of one sequence lives for the `labelprop` command, under the working folder.

    results/sources/<name>/              links to the recording's entries, and annotations/ -> the
                                         LabelMe folder below (dataset.root is results/sources)
    results/config/experiment/<name>.yaml  the experiment `ingest` writes (a Hydra search path)
    results/config/classes/<set>.yaml     a class set of the user's own (`ingest --classes FILE`)
    results/data/<dataset>/<name>/        the frame store, as the workflow's ingest rule writes it
    results/annotations/<name>/<id>.json  LabelMe files: suggested frames, then annotated ones; the
                                         one record of the annotations (every ingest reads them)
    results/<dataset>/<name>/annotations.json  the keyframe record: keyframe ids and a digest of
                                         each label map, the input of the jobs that read labels
    results/viewer/<name>/index.html      the review page
    results/export/<name>/                exports

Everything else (poses, superpixels, propagation) is the workflow's own output for that
experiment, so `labelprop run` and `snakemake` share one cache.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from labelprop.config.compose_cache import cached_compose
from labelprop.datasets.synthetic.settings import check_synthetic_config
from labelprop.errors import InputError
from labelprop.labelme.annotation_folder import KEYFRAME_RECORD
from labelprop.propagation.table2_runs import OURS, projection_run

NAME = re.compile(r"^[A-Za-z0-9_-]+$")


@dataclass
class Project:
    name: str
    workdir: Path

    def __post_init__(self):
        if not NAME.match(self.name):
            raise InputError(
                None, f"sequence name {self.name!r} may hold only letters, digits, '_' and '-': choose another name"
            )
        self.workdir = Path(self.workdir).resolve()

    @property
    def results(self) -> Path:
        return self.workdir / "results"

    @property
    def config_dir(self) -> Path:
        return self.results / "config"

    @property
    def experiment_file(self) -> Path:
        return self.config_dir / "experiment" / f"{self.name}.yaml"

    def class_set_file(self, name: str) -> Path:
        return self.config_dir / "classes" / f"{name}.yaml"

    @property
    def source_link(self) -> Path:
        return self.results / "sources" / self.name

    @property
    def annotations(self) -> Path:
        return self.results / "annotations" / self.name

    @property
    def viewer(self) -> Path:
        return self.results / "viewer" / self.name

    @property
    def exports(self) -> Path:
        return self.results / "export" / self.name

    def overrides(self, extra=()) -> list[str]:
        """Hydra overrides that select this sequence's experiment, then the user's own."""
        return [f"hydra.searchpath=[file://{self.config_dir}]", f"experiment={self.name}", *extra]

    def require(self) -> None:
        if not self.experiment_file.is_file():
            raise InputError(
                self.experiment_file,
                f"no sequence {self.name!r} in {self.workdir}: ingest it first "
                f"(labelprop ingest folder <recording> {self.name}), or run from the folder you ingested in",
            )

    def config(self, extra=()) -> dict:
        self.require()
        config = cached_compose(self.overrides(extra))
        check_synthetic_config(config)
        return config

    # --- the workflow's outputs for this sequence, under the composed config ---------------
    def store(self, config: dict) -> Path:
        return self.workdir / config["results"] / "data" / config["dataset"]["name"] / self.name

    def sequence_outputs(self, config: dict) -> Path:
        return self.workdir / config["results"] / config["dataset"]["name"] / self.name

    def keyframe_record(self, config: dict) -> Path:
        """What the workflow's label readers take as input (common.smk's keyframe_record)."""
        return self.sequence_outputs(config) / KEYFRAME_RECORD

    def poses(self, config: dict) -> Path:
        return self.sequence_outputs(config) / "poses" / f"{config['poses']['method']}.txt"

    def propagated(self, config: dict) -> Path:
        """Ours' default run (labelprop.propagation.table2_runs.OURS): what run, review, export and
        suggest read, the same folder as the workflow's."""
        return self.sequence_outputs(config) / "propagated" / OURS / projection_run(config, OURS)

    def calibration(self, config: dict) -> Path:
        """Ours' confidence calibrated on the sequence's own keyframes (calibration.smk's
        sequence_calibration_file): what the review page shows the confidence through."""
        return self.sequence_outputs(config) / "calibration" / OURS / f"{projection_run(config, OURS)}.json"

    def stretches(self, config: dict) -> Path:
        """Where ours' keyframe stretches are propagated (propagation.smk's stretch_dir)."""
        return self.sequence_outputs(config) / "propagated_stretches" / OURS / projection_run(config, OURS)

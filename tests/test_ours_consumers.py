"""One name for the best method: every consumer that takes "the" propagated labels reads ours
(labelprop.propagation.table2_runs.OURS, the refined decode), in the default and the smoke
experiment. The workflow is planned, not run: Snakemake's API builds the DAG of `all`, the
annotation budget and the propagation grid sweep (with a Potts sweep and a robustness axis added)
in a subprocess, which hands back every job's rule, wildcards, inputs and params."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

from labelprop.cli.project import Project
from labelprop.config.compose import compose_config
from labelprop.propagation.config_groups import GROUPS_READ, method_groups
from labelprop.propagation.table2_runs import OURS, default_runs
from labelprop.propagation.variant import parse_variant, with_potts
from labelprop.studies.robustness import METHODS as ROBUSTNESS_METHODS

REPO = Path(__file__).resolve().parents[1]
EXPERIMENTS = {"default": [], "smoke": ["experiment=smoke"]}
POTTS = [1.0, 5.0]
# a Potts sweep and one robustness axis, so their tables are planned too
STUDIES = [f"experiment.sweeps.potts=[{','.join(map(str, POTTS))}]", "experiment.robustness.translation_cm=[0,2]"]
TARGETS = ["all", "annotation_budget", "propagation_sweep"]
RUN = re.compile(r"/propagated/([^/]+)/([^/]+)$")

PLAN = """
import json, sys
from pathlib import Path
from snakemake.api import SnakemakeApi
from snakemake.settings.enums import Quietness
from snakemake.settings.types import ConfigSettings, DAGSettings, OutputSettings, ResourceSettings

snakefile, workdir, overrides, targets = sys.argv[1], sys.argv[2], json.loads(sys.argv[3]), sys.argv[4:]
with SnakemakeApi(OutputSettings(quiet={Quietness.ALL})) as api:
    flow = api.workflow(ResourceSettings(cores=1), ConfigSettings(config={"overrides": overrides}),
                        snakefile=Path(snakefile), workdir=Path(workdir))
    flow.dag(DAGSettings(targets=set(targets)))
    workflow = flow._workflow
    workflow._prepare_dag(forceall=False, ignore_incomplete=True, lock_warn_only=True, nolock=True)
    workflow._build_dag()
    named = lambda items: {k: v for k, v in items._allitems() if k}
    jobs = [{"rule": j.rule.name, "wildcards": dict(j.wildcards_dict), "files": list(j.input),
             "input": named(j.input), "params": named(j.params)} for j in workflow.dag.jobs]
print(json.dumps(jobs, default=str))
"""


@pytest.fixture(scope="module", params=list(EXPERIMENTS))
def planned(request, tmp_path_factory):
    """(composed config, every job of the plan) of one experiment."""
    overrides = [*EXPERIMENTS[request.param], *STUDIES]
    workdir = tmp_path_factory.mktemp(request.param)
    result = subprocess.run(
        [sys.executable, "-c", PLAN, str(REPO / "Snakefile"), str(workdir), json.dumps(overrides), *TARGETS],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert result.returncode == 0, result.stderr[-3000:]
    return compose_config(overrides), json.loads(result.stdout.splitlines()[-1])


def jobs_of(jobs: list[dict], rule: str) -> list[dict]:
    found = [j for j in jobs if j["rule"] == rule]
    assert found, f"the plan has no {rule} job"
    return found


def runs_read(paths) -> list[tuple[str, str]]:
    """(method, variant) of each propagated folder among `paths`, optical flow (the baseline) aside."""
    paths = [paths] if isinstance(paths, str) else paths
    runs = [match.groups() for p in paths if (match := RUN.search(p))]
    return [run for run in runs if run[0] != "optical_flow"]


def from_inputs(rule: str, key: str | None = None):
    """The runs every `rule` job reads from its input `key` (None: all its input files)."""
    return lambda jobs, cfg: [
        run for j in jobs_of(jobs, rule) for run in runs_read(j["files"] if key is None else j["input"][key])
    ]


def frame_every_runs(jobs, cfg):
    """The Table II runs that label every frame_every-th frame: those SegNet's Prop sets draw from."""
    every, rows = cfg["propagation"]["frame_every"], set(default_runs(cfg).rows.items())
    assert every != cfg["propagation"]["score_every"], "the experiment must tell the two apart"
    runs = [
        (j["wildcards"]["projection_method"], j["wildcards"]["variant"], j["params"]["label_every"])
        for j in jobs_of(jobs, "propagate_projection")
    ]
    return [(m, v) for m, v, label_every in runs if label_every == every and (m, v) in rows]


def budget_runs(jobs, cfg):
    """The method the budget curve propagates with; the groups it is handed are that method's."""
    ours = default_runs(cfg).runs[OURS]
    runs = []
    for job in jobs_of(jobs, "annotation_budget_points"):
        method = job["params"]["method"]
        assert job["params"]["groups"] == json.loads(json.dumps(method_groups(cfg, method, parse_variant(ours))))
        runs.append((method, ours))
    return runs


def calibration_runs(jobs, cfg):
    """Calibration calibrates every Table II row, ours among them, and propagates with ours' poses."""
    (holdout,) = jobs_of(jobs, "calibration_holdout")
    poses = parse_variant(default_runs(cfg).runs[OURS])["poses"]
    assert {Path(p).stem for p in holdout["input"]["poses"]} == {poses}
    return [(OURS, holdout["params"]["methods"][OURS]["variant"])]


def cli_folders(cfg) -> dict[str, str]:
    """sequence -> the folder `labelprop run`, `review`, `export` and `suggest` read
    (Project.propagated), relative to the working folder."""
    workdir = Path("/project")
    names = [s["name"] for s in cfg["experiment"]["propagation_sequences"]]
    return {name: str(Project(name, workdir).propagated(cfg).relative_to(workdir)) for name in names}


def cli_runs(jobs, cfg):
    return [run for folder in cli_folders(cfg).values() for run in runs_read(folder)]


# consumer -> the (method, variant) runs it takes as "the" propagated labels
CONSUMERS = {
    "all: the propagated targets": from_inputs("all"),
    "SegNet's Prop-small / Prop-large sets": from_inputs("segnet_trainsets", "propagated"),
    "labelled every frame_every-th frame": frame_every_runs,
    "review page (viewer)": from_inputs("viewer", "propagated"),
    "Fig. 5 'Ours'": from_inputs("figure_fig5", "ours"),
    "Fig. 4 (figure_propagation)": from_inputs("figure_propagation", "runs"),
    "calibration (its poses and ours' row)": calibration_runs,
    "annotation budget curve": budget_runs,
    "labelprop run / review / export / suggest": cli_runs,
}


@pytest.mark.parametrize("consumer", list(CONSUMERS))
def test_each_consumer_reads_ours_in_its_default_variant(planned, consumer):
    cfg, jobs = planned
    runs = CONSUMERS[consumer](jobs, cfg)
    assert runs, f"{consumer} reads no propagated run"
    assert set(runs) == {(OURS, default_runs(cfg).runs[OURS])}


def test_the_potts_sweep_sweeps_ours_one_distinct_variant_per_value(planned):
    cfg, jobs = planned
    ours = default_runs(cfg).runs[OURS]
    (table,) = jobs_of(jobs, "sweep_table")
    swept = {(r["method"], r["variant"], r["value"]) for r in table["params"]["runs"] if r["method"] != "optical_flow"}
    assert swept == {(OURS, with_potts(ours, value), value) for value in POTTS}
    assert len({variant for _, variant, _ in swept}) == len(POTTS)


def test_the_grid_sweep_varies_ours_one_distinct_variant_per_point(planned):
    cfg, jobs = planned
    (sweep,) = jobs_of(jobs, "propagation_sweep")
    grid = cfg["experiment"]["sweeps"]["grid"]
    variants = {(r["method"], r["variant"]) for r in sweep["params"]["runs"]}
    assert {method for method, _ in variants} == {OURS}
    assert len(variants) == len(grid["superpixels"]) * len(grid["occlusion"]) * len(grid["potts"])
    assert (OURS, default_runs(cfg).runs[OURS]) in variants


def test_the_robustness_curves_lead_with_ours_and_keep_projection_as_its_ablation(planned):
    cfg, jobs = planned
    (table,) = jobs_of(jobs, "robustness_table")
    methods = list(dict.fromkeys(p["method"] for p in table["params"]["points"]))
    assert methods == list(ROBUSTNESS_METHODS) == [OURS, "projection", "optical_flow"]
    assert (OURS, default_runs(cfg).runs[OURS]) in {(r["method"], r["variant"]) for r in table["params"]["runs"]}


def test_ours_reads_the_refined_groups_and_the_ablation_stays_a_table2_row(planned):
    cfg, jobs = planned
    assert OURS == "projection_refined" and "projection_refined" in GROUPS_READ[OURS]
    (table2,) = jobs_of(jobs, "propagation_table2")
    assert {"projection", OURS} <= {r["method"] for r in table2["params"]["runs"]}


def test_the_command_line_reads_the_folder_the_workflow_writes(planned):
    cfg, jobs = planned
    viewer = {j["wildcards"]["sequence"]: j["input"]["propagated"] for j in jobs_of(jobs, "viewer")}
    assert cli_folders(cfg) == viewer


def test_only_ours_labels_every_frame_every_th_frame_in_every_variant(planned):
    """The sweeps score ours on every frame_every-th frame; the other rows label the scored ones."""
    cfg, jobs = planned
    every = {True: cfg["propagation"]["frame_every"], False: cfg["propagation"]["score_every"]}
    for job in jobs_of(jobs, "propagate_projection"):
        assert job["params"]["label_every"] == every[job["wildcards"]["projection_method"] == OURS], job["wildcards"]

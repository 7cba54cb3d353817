# labelprop workflow: label propagation in RGB-D video and semantic mapping.
#   snakemake -j2 all                                              default experiment
#   snakemake -j2 all --config 'overrides=["experiment=smoke"]'    Hydra overrides
# The Hydra config is composed once here, validated, and handed to rules as plain dicts.

import sys
from pathlib import Path

sys.path.insert(0, str(Path(workflow.basedir) / "src"))

from labelprop.job_environment import set_job_environment

# Every job's numerical libraries get LABELPROP_THREADS threads (one by default) and keep freed
# memory for reuse; set before any of them is loaded here (labelprop.job_environment).
set_job_environment()

from labelprop.config.command_line import compose_command_line_config
from labelprop.datasets.synthetic.settings import check_synthetic_config

# --config 'overrides=[...]' is the only way in (labelprop.config.command_line)
CFG = compose_command_line_config(config, Path(workflow.basedir) / "config")
check_synthetic_config(CFG)  # the renderer's settings, before any job


# common.smk first: it defines every global and path helper the rule files read; the rule files
# themselves may come in any order (tests/test_workflow_includes.py).
include: "workflow/rules/common.smk"
include: "workflow/rules/data.smk"
include: "workflow/rules/download.smk"
include: "workflow/rules/poses.smk"
include: "workflow/rules/superpixels.smk"
include: "workflow/rules/propagation.smk"
include: "workflow/rules/evaluation.smk"
include: "workflow/rules/segnet.smk"
include: "workflow/rules/mapping.smk"
include: "workflow/rules/segmentation.smk"
include: "workflow/rules/mapping_ablation.smk"
include: "workflow/rules/sweeps.smk"
include: "workflow/rules/robustness.smk"
include: "workflow/rules/realism.smk"
include: "workflow/rules/calibration.smk"
include: "workflow/rules/annotation_budget.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/viewer.smk"
include: "workflow/rules/summary.smk"
include: "workflow/rules/speed.smk"


rule all:
    input:
        lambda w: all_targets(),  # common.smk
    default_target: True

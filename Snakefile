# labelprop workflow: label propagation in RGB-D video and semantic mapping.
#   snakemake -j2 all                                              default experiment
#   snakemake -j2 all --config 'overrides=["experiment=smoke"]'    Hydra overrides
# The Hydra config is composed once here, validated, and handed to rules as plain dicts.

import os
import sys
from pathlib import Path

# Jobs run side by side, one core each unless a rule declares more threads: keep numerical
# libraries (OpenMP, BLAS, torch) from starting a thread per core in every job.
for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

sys.path.insert(0, str(Path(workflow.basedir) / "src"))

from labelprop.config import compose_config

_overrides = config.get("overrides", [])
OVERRIDES = [_overrides] if isinstance(_overrides, str) else list(_overrides)
CFG = compose_config(OVERRIDES, config_dir=Path(workflow.basedir) / "config")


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
include: "workflow/rules/sweeps.smk"
include: "workflow/rules/realism.smk"
include: "workflow/rules/report.smk"


rule all:
    input:
        ALL_TARGETS,
    default_target: True

# labelprop workflow: label propagation in RGB-D video and semantic mapping.
#   snakemake -j2 all                                              default experiment
#   snakemake -j2 all --config 'overrides=["experiment=smoke"]'    Hydra overrides
# The Hydra config is composed once here, validated, and handed to rules as plain dicts.

import os
import sys
from pathlib import Path

# Jobs run side by side, one core each unless a rule declares more threads: keep numerical
# libraries from starting a thread per core in every job. LABELPROP_THREADS=N gives every job N
# OpenMP, BLAS (OpenBLAS, MKL), OpenCV and numba (the dense CRF's lattice) threads instead; tables do not depend on it
# (tests/test_reproducible.py). Values inherited from the shell are replaced, not kept. torch's
# thread count is segnet.num_threads (a config key, in SegNet's params): SegNet's weights depend
# on it, so it belongs to the experiment, not to the machine. Open3D sizes its own (oneTBB)
# thread pool and ignores all of these (docs/reproducibility.md).
THREADS = os.environ.get("LABELPROP_THREADS", "").strip()
if THREADS and not (THREADS.isdigit() and int(THREADS) > 0):
    raise ValueError(f"LABELPROP_THREADS must be a positive whole number of threads, found {THREADS!r}")
for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "OPENCV_FOR_THREADS_NUM", "NUMBA_NUM_THREADS"):
    os.environ[_var] = THREADS or "1"

sys.path.insert(0, str(Path(workflow.basedir) / "src"))

from labelprop.config import compose_config
from labelprop.datasets.synthetic.settings import check_synthetic_config
from labelprop.memory import with_malloc_tunables

# Every job keeps freed memory for reuse instead of page-faulting its per-frame arrays in afresh
# (labelprop.memory; a third of the CRF's time). Tunables the shell already sets are kept.
os.environ["GLIBC_TUNABLES"] = with_malloc_tunables(os.environ.get("GLIBC_TUNABLES"))
from labelprop.config.compose import ConfigError


def check_command_line_config(config):
    """Hydra overrides are the only way in: `--config experiment=smoke` would otherwise be
    ignored without a word (the run would use the default experiment)."""
    unknown = [key for key in config if key != "overrides"]
    if unknown:
        given = config.get("overrides", [])
        given = [given] if isinstance(given, str) else list(given) if isinstance(given, list) else []
        suggestion = ",".join(f'"{o}"' for o in [*given, *(f"{key}={config[key]}" for key in unknown)])
        names = ", ".join(repr(key) for key in unknown)
        raise ConfigError(
            f"unknown --config key{'s' if len(unknown) > 1 else ''} {names}; pass Hydra overrides as "
            f"--config 'overrides=[{suggestion}]' (the only --config key this workflow reads)"
        )
    overrides = config.get("overrides", [])
    if not isinstance(overrides, (str, list)) or not all(isinstance(o, str) for o in ([overrides] if isinstance(overrides, str) else overrides)):
        raise ConfigError(f"--config overrides must be a list of Hydra overrides such as 'overrides=[\"experiment=smoke\"]', found {overrides!r}")


check_command_line_config(config)
_overrides = config.get("overrides", [])
OVERRIDES = [_overrides] if isinstance(_overrides, str) else list(_overrides)
CFG = compose_config(OVERRIDES, config_dir=Path(workflow.basedir) / "config")
check_synthetic_config(CFG)  # the renderer's settings, before any job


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
include: "workflow/rules/calibration.smk"  # reads TABLE2_ROWS: after propagation.smk and evaluation.smk, before report.smk
include: "workflow/rules/annotation_budget.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/viewer.smk"
include: "workflow/rules/summary.smk"
include: "workflow/rules/speed.smk"


rule all:
    input:
        lambda w: all_targets(),  # common.smk
    default_target: True

# One-command set-up, reproduction and tests. Everything installs from environment.lock.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
JOBS   ?= 2
RESULTS ?= results
# paper 2's two condition runs (make reproduce-mapping-conditions), for make docs
MAPPING_GT_POSES    ?= results_mapping_gt_poses
MAPPING_CONSECUTIVE ?= results_mapping_consecutive

# Which torch build `setup` installs (docs/reproducibility.md, docs/gpu.md): cpu, the default, or
# cuda. An environment made with TORCH_BUILD=cuda remembers it (.venv/.torch-build-cuda), so later
# `make` calls keep it; `make setup TORCH_BUILD=cpu` switches back. TORCH_INDEX_URL: an extra
# package index that serves the asked build, where pip's configured sources do not.
TORCH_BUILD     ?= $(if $(wildcard $(VENV)/.torch-build-cuda),cuda,cpu)
TORCH_INDEX_URL ?=
TORCH_VERSION   := $(shell sed -n 's/^torch==//p' environment.lock)
TORCH_SPEC      := torch==$(TORCH_VERSION)$(if $(filter cpu,$(TORCH_BUILD)),+cpu)
TORCH_PIP_FLAGS := $(if $(TORCH_INDEX_URL),--extra-index-url $(TORCH_INDEX_URL))
# a switch of build makes the set-up out of date: to cuda through the missing marker file, back
# to cpu through a phony prerequisite
TORCH_STAMP     := $(if $(filter cuda,$(TORCH_BUILD)),$(VENV)/.torch-build-cuda,$(if $(wildcard $(VENV)/.torch-build-cuda),torch-build-switch))

.PHONY: setup reproduce reproduce-clean reproduce-all test smoke docs lock bench clean-results system-deps torch-check torch-build-switch

# every set-up ends with the torch check, also when nothing had to be installed
setup: $(STAMP)
	@$(MAKE) -s --no-print-directory torch-check TORCH_BUILD=$(TORCH_BUILD) BIN=$(BIN)

# Open3D's wheel links against libusb-1.0; install it when we may, otherwise say how.
system-deps:
	@if ! ldconfig -p 2>/dev/null | grep -q 'libusb-1.0.so.0'; then \
	  if [ "$$(id -u)" = "0" ] && command -v apt-get >/dev/null; then \
	    echo "installing libusb-1.0-0 (needed by Open3D)"; \
	    (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libusb-1.0-0) >/dev/null \
	      || { echo "error: could not install libusb-1.0-0; run: apt-get install -y libusb-1.0-0" >&2; exit 1; }; \
	  else \
	    echo "error: Open3D needs the system library libusb-1.0; run: apt-get install -y libusb-1.0-0" >&2; exit 1; \
	  fi; \
	fi

# The asked torch build goes in first (replacing the other build); the lock's torch==VERSION
# then finds it installed. torch-check and pip check make a wrong or inconsistent set-up fail here.
$(STAMP): environment.lock pyproject.toml $(TORCH_STAMP) | system-deps
	@case "$(TORCH_BUILD)" in cpu|cuda) ;; *) echo "error: TORCH_BUILD must be cpu or cuda, found '$(TORCH_BUILD)'" >&2; exit 1;; esac
	$(PYTHON) -m venv $(VENV)
	@installed=$$($(BIN)/python -c 'import torch; print("cuda" if torch.version.cuda else "cpu")' 2>/dev/null); \
	if [ -n "$$installed" ] && [ "$$installed" != "$(TORCH_BUILD)" ]; then \
	  echo "replacing the $$installed build of torch with the $(TORCH_BUILD) build"; $(BIN)/pip uninstall -y -q torch; \
	fi
	@echo "installing $(TORCH_SPEC) (TORCH_BUILD=$(TORCH_BUILD))"
	@$(BIN)/pip install -q $(TORCH_PIP_FLAGS) "$(TORCH_SPEC)" || { \
	  echo "error: pip found no $(TORCH_SPEC) for TORCH_BUILD=$(TORCH_BUILD); name an index that serves that build with" >&2; \
	  echo "  make setup TORCH_BUILD=$(TORCH_BUILD) TORCH_INDEX_URL=<index>   (docs/gpu.md)" >&2; exit 1; }
	$(BIN)/pip install -q -r environment.lock
	$(BIN)/pip install -q --no-deps --no-build-isolation -e .
	@$(MAKE) -s --no-print-directory torch-check TORCH_BUILD=$(TORCH_BUILD) BIN=$(BIN)
	$(BIN)/pip check
	@echo "compiling the dense CRF's lattice passes (numba, cached beside the sources)"
	$(BIN)/python -c "from labelprop.crf.dense_crf import compile_kernels; compile_kernels()"
	rm -f $(VENV)/.torch-build-cuda
	$(if $(filter cuda,$(TORCH_BUILD)),touch $(VENV)/.torch-build-cuda)
	touch $(STAMP)

$(VENV)/.torch-build-cuda: ;
torch-build-switch: ;

# Which torch build is installed, against the one asked for; stops with what to do when they differ.
define TORCH_CHECK_PY
import sys
import torch
want = sys.argv[1]
have = "cuda" if torch.version.cuda else "cpu"
if want not in ("cpu", "cuda"):
    sys.exit(f"error: TORCH_BUILD must be cpu or cuda, found {want!r}")
if have != want:
    fix = {"cpu": "name an index that serves the CPU wheel with TORCH_INDEX_URL=<index>",
           "cuda": "name an index that serves a CUDA wheel for your driver with TORCH_INDEX_URL=<index>"}[want]
    sys.exit(f"error: TORCH_BUILD={want} asked for the {want} build of torch, but torch {torch.__version__} "
             f"is the {have} build (torch.version.cuda={torch.version.cuda}); {fix} and rerun make setup "
             f"TORCH_BUILD={want}, or pass TORCH_BUILD={have} to keep it (docs/gpu.md)")
print(f"torch {torch.__version__}: the {have} build" + (f" (CUDA {torch.version.cuda})" if torch.version.cuda else "") + ", as asked")
endef
export TORCH_CHECK_PY

torch-check:
	@$(BIN)/python -c "$$TORCH_CHECK_PY" "$(TORCH_BUILD)"

reproduce: setup
	$(BIN)/snakemake --workflow-profile workflow/profiles/default -j$(JOBS) all

smoke: setup
	$(BIN)/snakemake --workflow-profile workflow/profiles/default -j$(JOBS) all --config 'overrides=["experiment=smoke"]'

# The clean synthetic world and the former default experiment (experiment=paper_clean), Table II
# only, into results_clean/: docs/results.md's clean-vs-realistic block compares it with results/.
reproduce-clean: setup
	$(BIN)/snakemake --workflow-profile workflow/profiles/default -j$(JOBS) results_clean/tables/propagation_table2.csv \
	  --config 'overrides=["experiment=paper_clean","results=results_clean"]'

# Accuracy against pose noise, depth-to-colour misregistration and keyframe spacing
# (experiment=robustness, docs/robustness.md) into results_robustness/: its own world (a
# registered sensor, exact poses), so none of the default run's cache; ~23 min on 2 cores (estimate
# in config/experiment/robustness.yaml).
.PHONY: reproduce-robustness
reproduce-robustness: setup
	$(BIN)/snakemake --workflow-profile workflow/profiles/default -j$(JOBS) all --config 'overrides=["experiment=robustness"]'

# Accuracy against annotated keyframes, uniform spacing against `labelprop suggest`
# (experiment=annotation_budget, docs/annotation_budget.md) into results_annotation_budget/.
.PHONY: reproduce-annotation-budget
reproduce-annotation-budget: setup
	$(BIN)/snakemake --workflow-profile workflow/profiles/default -j$(JOBS) annotation_budget --config 'overrides=["experiment=annotation_budget"]'

# Paper 2's Table 3 taken apart (docs/mapping_ablation.md): in results/, reusing the default run's cache.
.PHONY: reproduce-mapping-ablation
reproduce-mapping-ablation: setup
	$(BIN)/snakemake --workflow-profile workflow/profiles/default -j$(JOBS) mapping_ablation --config 'overrides=["experiment=mapping_ablation"]'

# Paper 2 on ground-truth poses and in the consecutive-frame regime, each in its own folder;
# make docs sets them beside the default run (labelprop.studies.mapping_comparison).
.PHONY: reproduce-mapping-conditions
reproduce-mapping-conditions: setup
	$(BIN)/snakemake --workflow-profile workflow/profiles/default -j$(JOBS) all --config 'overrides=["experiment=mapping_gt_poses"]'
	$(BIN)/snakemake --workflow-profile workflow/profiles/default -j$(JOBS) all --config 'overrides=["experiment=mapping_consecutive"]'

# The every-keyframe weights swept on the development split (experiment=dev, results_dev/;
# labelprop.studies.every_keyframe_sweep): Table II of the dev scenes, then the every-keyframe
# row again for each setting; make docs puts the table in docs/propagation.md.
.PHONY: reproduce-every-keyframe-sweep
reproduce-every-keyframe-sweep: setup
	$(BIN)/python -m labelprop.studies.every_keyframe_sweep --cores $(JOBS) --out build/every_keyframe_sweep.md

# The Potts and split-ratio sweeps on the development split (results_dev/, the dev run's cache
# plus each sweep's own points); make docs puts their tables in docs/report.md.
.PHONY: reproduce-sweeps
reproduce-sweeps: setup
	$(BIN)/snakemake --workflow-profile workflow/profiles/default -j$(JOBS) --config 'overrides=["experiment=sweep_potts"]' -- results_dev/tables/sweep_potts.csv results_dev/figures/sweeps/potts.png
	$(BIN)/snakemake --workflow-profile workflow/profiles/default -j$(JOBS) --config 'overrides=["experiment=sweep_keyframes"]' -- results_dev/tables/sweep_split_ratio.csv results_dev/figures/sweeps/split_ratio.png

# The default run again with numpy's, OpenBLAS's and oneDNN's SIMD kernels held back to SSE4
# (labelprop.studies.code_path_spread.CODE_PATHS: the code paths another CPU takes), in
# results_code_paths/; make docs compares it with results/ in docs/reproducibility.md.
.PHONY: reproduce-code-paths
reproduce-code-paths: setup
	NPY_DISABLE_CPU_FEATURES="X86_V3 X86_V4 AVX512_ICL AVX512_SPR" OPENBLAS_CORETYPE=Nehalem ONEDNN_MAX_CPU_ISA=SSE41 \
	  $(BIN)/snakemake --workflow-profile workflow/profiles/default -j$(JOBS) all --config 'overrides=["results=results_code_paths"]'

# Paper 2's Table 3 claim on 24 scenes, enough to decide it (experiment=mapping_power, its own
# folder, about 30 min on 2 cores); make docs sets its verdict on the front page.
.PHONY: reproduce-mapping-power
reproduce-mapping-power: setup
	$(BIN)/snakemake --workflow-profile workflow/profiles/default -j$(JOBS) all --config 'overrides=["experiment=mapping_power"]'

# Paper 1's Table III claim "GT+Prop-large beats GT" on 16 seeds, every model trained to
# convergence on validation sequences (experiment=table3_power, its own folder, about 27 min on
# 2 cores); make docs sets its verdict on the front page.
.PHONY: reproduce-table3-power
reproduce-table3-power: setup
	$(BIN)/snakemake --workflow-profile workflow/profiles/default -j$(JOBS) all --config 'overrides=["experiment=table3_power"]'

# Every study: the default run, the clean world, the robustness curves, the annotation budget,
# paper 2's studies, the sweeps on the development split and the two power runs.
reproduce-all: reproduce reproduce-clean reproduce-robustness reproduce-annotation-budget reproduce-mapping-ablation reproduce-mapping-conditions reproduce-every-keyframe-sweep reproduce-sweeps reproduce-mapping-power reproduce-table3-power

# Lint and format check (ruff, settings in pyproject.toml), then the suite; --dist loadgroup: the
# tests sharing the smoke runs (xdist_group "smoke") stay on one worker. A passing suite leaves
# its counts and time in build/test_suite.md, which make docs puts in the README; --durations lists
# the 25 slowest tests, so every run shows where the time goes.
test: setup
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	@mkdir -p build
	$(BIN)/python -m pytest -n $(JOBS) --dist loadgroup -q --durations=25 --junitxml=build/pytest.xml
	@$(BIN)/python -c "$$SUITE_TIME_PY" build/pytest.xml $(JOBS) > build/test_suite.md

define SUITE_TIME_PY
import sys
import xml.etree.ElementTree as ET
suite = ET.parse(sys.argv[1]).getroot()
suite = suite if suite.tag == "testsuite" else suite.find("testsuite")
n, skipped = int(suite.get("tests")), int(suite.get("skipped"))
failed = int(suite.get("failures")) + int(suite.get("errors"))
print(f"Measured on the last `make test` here: {n - skipped - failed} tests passed and {skipped} skipped "
      f"(each names its reason) in {float(suite.get('time')) / 60:.1f} min on {sys.argv[2]} workers.")
endef
export SUITE_TIME_PY

# Every generated block of the README and docs/ (between <!-- <name>:begin --> and <!-- <name>:end -->),
# from the run in RESULTS (default results/): the README's headline block (labelprop.reporting.front_page),
# docs/results.md from results/summary.md, the stage pages' readings of Table II and III, and, when
# their runs exist, the clean-world, robustness, annotation-budget and paper-2 blocks; also the
# configuration reference docs/config.md from the schemas and the code map of docs/development.md.
docs: setup
	$(BIN)/python -m labelprop.config.describe --page > docs/config.md.tmp && mv docs/config.md.tmp docs/config.md
	$(BIN)/python -m labelprop.reporting.code_map --write docs/development.md
	$(BIN)/python -m labelprop.reporting.front_page --results $(RESULTS) --out $(RESULTS)/front_page.md \
	  $(if $(wildcard results_mapping_power/summary.md),--power results_mapping_power) \
	  $(if $(wildcard results_table3_power/summary.md),--power results_table3_power)
	$(BIN)/python -m labelprop.reporting.docs_block --block headline --summary $(RESULTS)/front_page.md --readme README.md
	$(BIN)/python -m labelprop.reporting.docs_block --summary $(RESULTS)/summary.md --readme docs/results.md
	$(BIN)/python -m labelprop.reporting.docs_block --block table2 --summary $(RESULTS)/tables/propagation_table2_reading.md --readme docs/propagation.md
	$(BIN)/python -m labelprop.reporting.docs_block --block table3 --summary $(RESULTS)/tables/propagation_table3_reading.md --readme docs/segnet.md
	@if [ -f build/test_suite.md ]; then \
	  $(BIN)/python -m labelprop.reporting.docs_block --block test_time --summary build/test_suite.md --readme README.md; \
	else echo "no build/test_suite.md yet: make test fills the README's test-time line"; fi
	@if [ -f build/lens_blur.md ]; then \
	  $(BIN)/python -m labelprop.reporting.docs_block --block lens_blur --summary build/lens_blur.md --readme docs/realistic_scenes.md; \
	else echo "no build/lens_blur.md yet: python -m labelprop.realism.lens_blur ... --out build/lens_blur.md fills docs/realistic_scenes.md's lens blur table"; fi
	@if [ -f results_dev/tables/sweep_potts.csv ] || [ -f results_dev/tables/sweep_split_ratio.csv ]; then \
	  $(BIN)/python -m labelprop.studies.sweep_reading --out build/sweeps.md \
	  && $(BIN)/python -m labelprop.reporting.docs_block --block sweeps --summary build/sweeps.md --readme docs/report.md; \
	else echo "no results_dev/tables/sweep_*.csv yet: make reproduce-sweeps fills docs/report.md's sweep tables"; fi
	@if [ -f results_code_paths/summary.md ]; then \
	  $(BIN)/python -m labelprop.studies.code_path_spread --runs $(RESULTS) results_code_paths --out build/code_paths.md \
	  && $(BIN)/python -m labelprop.reporting.docs_block --block code_paths --summary build/code_paths.md --readme docs/reproducibility.md; \
	else echo "no results_code_paths/ yet: make reproduce-code-paths fills docs/reproducibility.md's spread"; fi
	@if [ -f results_table3_power/tables/propagation_table3_reading.md ]; then \
	  $(BIN)/python -m labelprop.reporting.docs_block --block table3_power --summary results_table3_power/tables/propagation_table3_reading.md --readme docs/segnet.md; \
	  $(BIN)/python -m labelprop.reporting.docs_block --block table3_power_runtime --summary results_table3_power/benchmarks/speed_summary.md --readme docs/segnet.md; \
	else echo "no results_table3_power/ yet: make reproduce-table3-power fills docs/segnet.md's converged Table III"; fi
	@if [ -f results_mapping_power/tables/mapping_table3.md ]; then \
	  $(BIN)/python -m labelprop.reporting.docs_block --block mapping_power --summary results_mapping_power/tables/mapping_table3.md --readme docs/mapping.md; \
	else echo "no results_mapping_power/ yet: make reproduce-mapping-power fills docs/mapping.md's 24-scene Table 3"; fi
	@if [ -f build/every_keyframe_sweep.md ]; then \
	  $(BIN)/python -m labelprop.reporting.docs_block --block every_keyframe_sweep --summary build/every_keyframe_sweep.md --readme docs/propagation.md; \
	else echo "no build/every_keyframe_sweep.md yet: make reproduce-every-keyframe-sweep fills docs/propagation.md's sweep table"; fi
	@if [ -f benchmarks/out/own_video.md ]; then \
	  $(BIN)/python -m labelprop.reporting.docs_block --block own_video --summary benchmarks/out/own_video.md --readme docs/own_video.md; \
	else echo "no benchmarks/out/own_video.md yet: benchmarks/bench_own_video.py fills docs/own_video.md's walk"; fi
	@if [ -f results_clean/tables/propagation_table2.csv ]; then \
	  $(BIN)/python -m labelprop.studies.world_comparison --clean results_clean --realistic $(RESULTS) --out $(RESULTS)/world_comparison.md \
	  && $(BIN)/python -m labelprop.reporting.docs_block --block worlds --summary $(RESULTS)/world_comparison.md --readme docs/results.md; \
	else echo "no results_clean/ yet: make reproduce-clean fills docs/results.md's clean-vs-realistic block"; fi
	@if [ -f results_robustness/tables/robustness.md ]; then \
	  $(BIN)/python -m labelprop.reporting.docs_block --block robustness --summary results_robustness/tables/robustness.md --readme docs/robustness.md; \
	else echo "no results_robustness/ yet: make reproduce-robustness fills docs/robustness.md's table"; fi
	@if [ -f results_annotation_budget/tables/annotation_budget.md ]; then \
	  $(BIN)/python -m labelprop.reporting.docs_block --block annotation_budget --summary results_annotation_budget/tables/annotation_budget.md --readme docs/annotation_budget.md; \
	else echo "no results_annotation_budget/ yet: make reproduce-annotation-budget fills docs/annotation_budget.md's table"; fi
	@if [ -f $(MAPPING_GT_POSES)/tables/mapping_table3.csv ] && [ -f $(MAPPING_CONSECUTIVE)/tables/mapping_table3.csv ]; then \
	  $(BIN)/python -m labelprop.studies.mapping_comparison --run "default=$(RESULTS)" --run "ground-truth poses=$(MAPPING_GT_POSES)" \
	    --run "consecutive frames=$(MAPPING_CONSECUTIVE)" --out $(RESULTS)/mapping_comparison.md \
	  && $(BIN)/python -m labelprop.reporting.docs_block --block mapping_runs --summary $(RESULTS)/mapping_comparison.md --readme docs/mapping.md; \
	else echo "no results_mapping_gt_poses/ or results_mapping_consecutive/ yet: make reproduce-mapping-conditions fills docs/mapping.md's paper-2 conditions block"; fi
	@if [ -f $(RESULTS)/tables/mapping_table3_ablation_reading.md ]; then \
	  $(BIN)/python -m labelprop.reporting.docs_block --block mapping_ablation --summary $(RESULTS)/tables/mapping_table3_ablation_reading.md --readme docs/mapping_ablation.md \
	  && $(BIN)/python -m labelprop.reporting.docs_block --block mapping_ablation_table --summary $(RESULTS)/tables/mapping_table3_ablation.md --readme docs/mapping_ablation.md \
	  && $(BIN)/python -m labelprop.reporting.docs_block --block mapping_ablation --summary $(RESULTS)/tables/mapping_table3_ablation_reading.md --readme docs/mapping.md; \
	else echo "no $(RESULTS)/tables/mapping_table3_ablation_reading.md yet: make reproduce-mapping-ablation fills docs/mapping_ablation.md and docs/mapping.md's ablation block"; fi
	@if [ -f benchmarks/out/summary.md ]; then \
	  $(BIN)/python -m labelprop.reporting.docs_block --block bench --summary benchmarks/out/summary.md --readme docs/speed.md; \
	else echo "no benchmarks/out/summary.md yet: make bench fills the benchmark tables"; fi
	@if [ -f $(RESULTS)/benchmarks/speed.md ]; then \
	  $(BIN)/python -m labelprop.reporting.docs_block --block speed --summary $(RESULTS)/benchmarks/speed.md --readme docs/speed.md \
	  && $(BIN)/python -m labelprop.reporting.docs_block --block runtime --summary $(RESULTS)/benchmarks/speed_summary.md --readme README.md \
	  && $(BIN)/python -m labelprop.reporting.docs_block --block runtime --summary $(RESULTS)/benchmarks/speed_summary.md --readme docs/running.md; \
	else echo "no $(RESULTS)/benchmarks/speed.md yet: make reproduce fills docs/speed.md's run table"; fi

# Every stage's benchmark, then one summary of each against its peer library (benchmarks/out/summary.md).
bench: setup
	@for b in benchmarks/bench_*.py; do echo "== $$b"; $(BIN)/python $$b || exit 1; done
	$(BIN)/python benchmarks/summary.py

# Regenerate the lock from pyproject's direct dependencies in a throw-away venv.
lock:
	rm -rf build/lockenv && $(PYTHON) -m venv build/lockenv
	build/lockenv/bin/pip install -q $(TORCH_PIP_FLAGS) "$(TORCH_SPEC)" && build/lockenv/bin/pip install -q ".[test]"
	build/lockenv/bin/pip freeze --all --exclude labelprop --exclude pip | sed 's/^torch==\(.*\)+cpu$$/torch==\1/' > environment.lock
	rm -rf build/lockenv

clean-results:
	rm -rf results .snakemake

# One-command set-up, reproduction and tests. Everything installs from environment.lock.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
JOBS   ?= 2

.PHONY: setup reproduce test smoke lock bench clean-results system-deps

setup: $(STAMP)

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

$(STAMP): environment.lock pyproject.toml | system-deps
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install -q -r environment.lock
	$(BIN)/pip install -q --no-deps --no-build-isolation -e .
	touch $(STAMP)

reproduce: setup
	$(BIN)/snakemake --workflow-profile workflow/profiles/default -j$(JOBS) all

smoke: setup
	$(BIN)/snakemake --workflow-profile workflow/profiles/default -j$(JOBS) all --config 'overrides=["experiment=smoke"]'

test: setup
	$(BIN)/python -m pytest -n $(JOBS) -q

bench: setup
	@for b in benchmarks/bench_*.py; do echo "== $$b"; $(BIN)/python $$b || exit 1; done

# Regenerate the lock from pyproject's direct dependencies in a throw-away venv.
lock:
	rm -rf build/lockenv && $(PYTHON) -m venv build/lockenv
	build/lockenv/bin/pip install -q torch==2.13.0 && build/lockenv/bin/pip install -q ".[test]"
	build/lockenv/bin/pip freeze --all --exclude labelprop --exclude pip | sed 's/^torch==\(.*\)+cpu$$/torch==\1/' > environment.lock
	rm -rf build/lockenv

clean-results:
	rm -rf results .snakemake

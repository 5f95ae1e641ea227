# Two commands on a fresh machine: `make run` and `make test` (both create .venv if needed).
PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
export WANDB_MODE ?= offline

.PHONY: setup run test lint format clean calibrate gallery

setup: $(STAMP)

# Plain pip: the exact torch pin resolves to the CPU wheel on this kind of machine.
$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -e '.[dev]'
	touch $(STAMP)

run: setup
	$(PY) -m tamp_ll.run experiment=solve domain=books sampler=uniform num_problems=20 seed=0

test: setup
	$(PY) -m pytest

lint: setup
	$(VENV)/bin/ruff check tamp_ll tests
	$(VENV)/bin/ruff format --check tamp_ll tests

format: setup
	$(VENV)/bin/ruff check --fix tamp_ll tests
	$(VENV)/bin/ruff format tamp_ll tests

# Uniform-sampler calibration of the five planar domains (docs/planar_suite.md).
CALIBRATION_DIR ?= multirun/calibration
calibrate: setup
	rm -rf $(CALIBRATION_DIR)
	$(PY) -m tamp_ll.run -m experiment=solve domain=books,cups,boxes,sticks,blocks \
		sampler=uniform num_problems=50 seed=0 progress=false \
		hydra/launcher=joblib hydra.launcher.n_jobs=2 hydra.sweep.dir=$(CALIBRATION_DIR)
	$(PY) -m tamp_ll.analysis.calibration $(CALIBRATION_DIR)

gallery: setup
	$(PY) -m tamp_ll.analysis.gallery --out docs/gallery

clean:
	rm -rf $(VENV) outputs multirun wandb .pytest_cache .ruff_cache
	find . -name __pycache__ -type d -prune -exec rm -rf {} +

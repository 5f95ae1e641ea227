# Two commands on a fresh machine: `make run` and `make test` (both create .venv if needed).
PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
export WANDB_MODE ?= offline
# e.g. AGGREGATE_FLAGS=--wandb: the study aggregators also log their figures and tables to wandb
AGGREGATE_FLAGS ?=

.PHONY: setup run solve test lint format check-install bench calibrate calibrate-household \
	gallery gallery-household lifelong-small lifelong-small-competence lifelong-small-scene \
	lifelong-small-per-domain lifelong-small-base-share lifelong-small-replay-rows lifelong-paper-per-domain lifelong-household-scene-split \
	lifelong-paper lifelong-household lifelong-household-paper-epochs study-small clean \
	results-collect results-status results-pages results-check

setup: $(STAMP)

# Plain pip: the exact torch pin resolves to the CPU wheel on this kind of machine.
$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -e '.[dev]'
	touch $(STAMP)

# The main job: a short lifelong stream (mixture + replay on books then boxes).
run: setup
	$(PY) -m tamp_ll.run experiment=lifelong lifelong=demo seed=0

# Plan 20 books problems with the uniform sampler.
solve: setup
	$(PY) -m tamp_ll.run experiment=solve domain=books sampler=uniform num_problems=20 seed=0

# The hash seed tamp_ll/run.py pins for every run (the task planner's skeletons depend on it).
test: setup
	PYTHONHASHSEED=0 $(PY) -m pytest

lint: setup
	$(VENV)/bin/ruff check tamp_ll tests
	$(VENV)/bin/ruff format --check tamp_ll tests
	$(VENV)/bin/mypy  # core, planning and models ([tool.mypy] in pyproject.toml)

format: setup
	$(VENV)/bin/ruff check --fix tamp_ll tests
	$(VENV)/bin/ruff format tamp_ll tests

# A non-editable copy of the package (configs are package data) must run from anywhere.
check-install: setup
	rm -rf build/check-install && mkdir -p build/check-install
	$(PY) -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation \
		--target build/check-install/site .
	cd build/check-install && PYTHONPATH=site ../../$(PY) -c \
		"import tamp_ll, sys; assert 'check-install/site' in tamp_ll.__file__, tamp_ll.__file__"
	cd build/check-install && PYTHONPATH=site ../../$(PY) -m tamp_ll.run experiment=solve \
		num_problems=1 progress=false hydra.run.dir=run
	test -s build/check-install/run/summary.json

bench: setup
	$(PY) -m tamp_ll.run experiment=benchmark

# Uniform-sampler calibration of the five planar domains (docs/planar_suite.md).
CALIBRATION_DIR ?= multirun/calibration
calibrate: setup
	rm -rf $(CALIBRATION_DIR)
	$(PY) -m tamp_ll.run -m experiment=solve domain=$(PLANAR_MEMBERS) \
		sampler=uniform num_problems=50 seed=0 progress=false \
		hydra/launcher=joblib hydra.launcher.n_jobs=2 hydra.sweep.dir=$(CALIBRATION_DIR)
	$(PY) -m tamp_ll.analysis.calibration $(CALIBRATION_DIR)

# Hand-crafted-sampler calibration of the ten household families (docs/household.md).
HOUSEHOLD_CALIBRATION_DIR ?= multirun/calibration_household
# The domain names live in tamp_ll/domains/registry.py (`=`: read when a recipe runs, after setup).
PLANAR_MEMBERS = $(shell $(PY) -m tamp_ll.domains.registry planar)
HOUSEHOLD_FAMILIES = $(shell $(PY) -m tamp_ll.domains.registry household)
calibrate-household: setup
	rm -rf $(HOUSEHOLD_CALIBRATION_DIR)
	$(PY) -m tamp_ll.run -m experiment=solve domain=$(HOUSEHOLD_FAMILIES) \
		sampler=handcrafted num_problems=48 seed=0 progress=false render_plans=0 \
		hydra/launcher=joblib hydra.launcher.n_jobs=2 hydra.sweep.dir=$(HOUSEHOLD_CALIBRATION_DIR)
	$(PY) -m tamp_ll.analysis.calibration $(HOUSEHOLD_CALIBRATION_DIR)

gallery: setup
	$(PY) -m tamp_ll.analysis.gallery --out docs/gallery

gallery-household: setup
	$(PY) -m tamp_ll.analysis.gallery --household --out docs/household

# The lifelong results of the README: the `small` preset, 3 seeds each: uniform; the mixture
# with replay, finetune (with the forgetting evaluation) and retrain; the single-model methods
# generic and specialized with replay; NSRT + replay (about 1 ms a sample here, 2x the others;
# docs/performance.md). LIFELONG_SEEDS_SHORT: the seeds of the one-seed variants below.
LIFELONG_DIR ?= multirun/lifelong_small
LIFELONG_SEEDS ?= 0,1,2
LIFELONG_SEEDS_SHORT ?= 0
LIFELONG_SINGLES ?= generic,specialized
LIFELONG_SWEEP = $(PY) -m tamp_ll.run -m experiment=lifelong lifelong=small \
	progress=false hydra/launcher=joblib hydra.launcher.n_jobs=2
lifelong-small: setup
	rm -rf $(LIFELONG_DIR)
	$(LIFELONG_SWEEP) seed=$(LIFELONG_SEEDS) sampler=uniform hydra.sweep.dir=$(LIFELONG_DIR)/uniform
	$(LIFELONG_SWEEP) seed=$(LIFELONG_SEEDS) sampler=mixture strategy=replay,retrain \
		hydra.sweep.dir=$(LIFELONG_DIR)/mixture
	$(LIFELONG_SWEEP) seed=$(LIFELONG_SEEDS) sampler=mixture strategy=finetune \
		lifelong.forgetting_eval=true hydra.sweep.dir=$(LIFELONG_DIR)/mixture_finetune
	$(LIFELONG_SWEEP) seed=$(LIFELONG_SEEDS) sampler=$(LIFELONG_SINGLES) strategy=replay \
		hydra.sweep.dir=$(LIFELONG_DIR)/single_models
	$(LIFELONG_SWEEP) seed=$(LIFELONG_SEEDS) sampler=nsrt strategy=replay \
		hydra.sweep.dir=$(LIFELONG_DIR)/nsrt
	$(PY) -m tamp_ll.analysis.lifelong $(AGGREGATE_FLAGS) $(LIFELONG_DIR)

# The outcome-aware mixture (issue 16) beside those runs: competence, competence_plan and
# competence_next (the next-step outcome) on seeds 0-2, and the other variants (combined
# with the geometric weights; evidence reset or halved at a model update) on seed 0.
lifelong-small-competence: setup
	$(LIFELONG_SWEEP) seed=$(LIFELONG_SEEDS) sampler=mixture strategy=replay \
		sampler/weighting=competence hydra.sweep.dir=$(LIFELONG_DIR)/mixture_competence
	$(LIFELONG_SWEEP) seed=$(LIFELONG_SEEDS) sampler=mixture strategy=replay \
		sampler/weighting=competence_plan,competence_next \
		hydra.sweep.dir=$(LIFELONG_DIR)/mixture_competence_outcomes
	$(LIFELONG_SWEEP) seed=$(LIFELONG_SEEDS_SHORT) sampler=mixture strategy=replay \
		sampler/weighting=competence_geometric,competence_reset,competence_decay \
		hydra.sweep.dir=$(LIFELONG_DIR)/mixture_competence_variants
	$(PY) -m tamp_ll.analysis.lifelong $(AGGREGATE_FLAGS) $(LIFELONG_DIR)

# The scene features (issue 17) in the lifelong stream: mixture + replay under features=scene.
lifelong-small-scene: setup
	$(LIFELONG_SWEEP) seed=$(LIFELONG_SEEDS) sampler=mixture strategy=replay features=scene \
		hydra.sweep.dir=$(LIFELONG_DIR)/mixture_scene
	$(PY) -m tamp_ll.analysis.lifelong $(AGGREGATE_FLAGS) $(LIFELONG_DIR)

# Models scoped to their domain (issue 32): mixture + replay with no model shared across the
# stream's domains (lifelong.model_scope=domain), beside the paper's sharing.
lifelong-small-per-domain: setup
	$(LIFELONG_SWEEP) seed=$(LIFELONG_SEEDS) sampler=mixture strategy=replay \
		lifelong.model_scope=domain hydra.sweep.dir=$(LIFELONG_DIR)/mixture_per_domain
	$(PY) -m tamp_ll.analysis.lifelong $(AGGREGATE_FLAGS) $(LIFELONG_DIR)

# Issue 32: mixture + replay with an exploration share for the base sampler (sampler.base_share).
BASE_SHARE ?= 0.2
lifelong-small-base-share: setup
	$(LIFELONG_SWEEP) seed=$(LIFELONG_SEEDS) sampler=mixture strategy=replay \
		sampler.base_share=$(BASE_SHARE) hydra.sweep.dir=$(LIFELONG_DIR)/mixture_base_share
	$(PY) -m tamp_ll.analysis.lifelong $(AGGREGATE_FLAGS) $(LIFELONG_DIR)

# Issue 32: mixture + replay with every row of a replay step weighted the same.
lifelong-small-replay-rows: setup
	$(LIFELONG_SWEEP) seed=$(LIFELONG_SEEDS) sampler=mixture strategy=replay \
		strategy.replay_weighting=rows hydra.sweep.dir=$(LIFELONG_DIR)/mixture_replay_rows
	$(PY) -m tamp_ll.analysis.lifelong $(AGGREGATE_FLAGS) $(LIFELONG_DIR)

# The paper's 2D protocol end to end (lifelong=paper: 2,500 problems, 50 updates, 1,000 / 100
# epochs): uniform and mixture + replay, one job at a time, each planning and fitting on
# both cores (lifelong.workers=2). About 35 minutes (uniform) and 55 (mixture) on 2 quiet
# cores (docs/results/lifelong_paper). PAPER_LOOP=plain fits the same models without Lightning.
PAPER_DIR ?= multirun/lifelong_paper
PAPER_SEEDS ?= 0,1
PAPER_LOOP ?= lightning
PAPER_SWEEP = $(PY) -m tamp_ll.run -m experiment=lifelong lifelong=paper progress=false \
	lifelong.workers=2 trainer.loop=$(PAPER_LOOP) seed=$(PAPER_SEEDS)
lifelong-paper: setup
	$(PAPER_SWEEP) sampler=uniform hydra.sweep.dir=$(PAPER_DIR)/uniform
	$(PAPER_SWEEP) sampler=mixture strategy=replay hydra.sweep.dir=$(PAPER_DIR)/mixture
	$(PY) -m tamp_ll.analysis.lifelong $(AGGREGATE_FLAGS) $(PAPER_DIR)

# Issue 32 at the paper's protocol: mixture + replay with models per domain
# (lifelong.model_scope=domain), both seeds at once, one core each.
lifelong-paper-per-domain: setup
	$(PY) -m tamp_ll.run -m experiment=lifelong lifelong=paper progress=false seed=$(PAPER_SEEDS) \
		hydra/launcher=joblib hydra.launcher.n_jobs=2 sampler=mixture strategy=replay \
		lifelong.model_scope=domain hydra.sweep.dir=$(PAPER_DIR)/mixture_per_domain
	$(PY) -m tamp_ll.analysis.lifelong $(AGGREGATE_FLAGS) $(PAPER_DIR)

# The household lifelong results: mixture + replay (geometric and competence weightings)
# against the hand-crafted samplers, with the
# small preset's epochs (300 from scratch, 30 per replay update) to fit the 2-core budget.
HOUSEHOLD_LIFELONG_DIR ?= multirun/lifelong_household
HOUSEHOLD_SEEDS ?= 0
HOUSEHOLD_SWEEP = $(PY) -m tamp_ll.run -m experiment=lifelong lifelong=household \
	seed=$(HOUSEHOLD_SEEDS) progress=false
lifelong-household: setup
	rm -rf $(HOUSEHOLD_LIFELONG_DIR)
	$(HOUSEHOLD_SWEEP) sampler=handcrafted hydra.sweep.dir=$(HOUSEHOLD_LIFELONG_DIR)/handcrafted
	$(HOUSEHOLD_SWEEP) sampler=mixture strategy=replay model.epochs=300 model.replay_epochs=30 \
		hydra.sweep.dir=$(HOUSEHOLD_LIFELONG_DIR)/mixture
	$(HOUSEHOLD_SWEEP) sampler=mixture strategy=replay sampler/weighting=competence \
		model.epochs=300 model.replay_epochs=30 hydra.sweep.dir=$(HOUSEHOLD_LIFELONG_DIR)/mixture_competence
	$(PY) -m tamp_ll.analysis.lifelong $(AGGREGATE_FLAGS) $(HOUSEHOLD_LIFELONG_DIR)

# The household scene group split into its three changes (issue 34), mixture + replay at the
# short epochs: the scene features alone (world-frame NavigateTo params, no pre-check), with
# the target-frame params, and with the pre-check too (features=scene as is).
lifelong-household-scene-split: setup
	$(HOUSEHOLD_SWEEP) sampler=mixture strategy=replay model.epochs=300 model.replay_epochs=30 \
		features=scene +features.nav_params=world sampler.proposal_precheck=false \
		hydra.sweep.dir=$(HOUSEHOLD_LIFELONG_DIR)/scene_features_only
	$(HOUSEHOLD_SWEEP) sampler=mixture strategy=replay model.epochs=300 model.replay_epochs=30 \
		features=scene sampler.proposal_precheck=false \
		hydra.sweep.dir=$(HOUSEHOLD_LIFELONG_DIR)/scene_target_frame
	$(HOUSEHOLD_SWEEP) sampler=mixture strategy=replay model.epochs=300 model.replay_epochs=30 \
		features=scene hydra.sweep.dir=$(HOUSEHOLD_LIFELONG_DIR)/scene_precheck
	$(PY) -m tamp_ll.analysis.lifelong $(AGGREGATE_FLAGS) $(HOUSEHOLD_LIFELONG_DIR)

# The household stream at the paper's epochs (1,000 from scratch, 100 per replay update, the
# config default): the geometric mixture and competence_plan + scene, each with replay. The
# hand-crafted sampler trains nothing, so its jobs are lifelong_household_pinned's.
HOUSEHOLD_PAPER_DIR ?= multirun/lifelong_household_paper_epochs
lifelong-household-paper-epochs: setup
	$(HOUSEHOLD_SWEEP) sampler=mixture strategy=replay hydra.sweep.dir=$(HOUSEHOLD_PAPER_DIR)/mixture
	$(HOUSEHOLD_SWEEP) sampler=mixture strategy=replay sampler/weighting=competence_plan features=scene \
		hydra.sweep.dir=$(HOUSEHOLD_PAPER_DIR)/mixture_plan_scene
	$(PY) -m tamp_ll.analysis.lifelong $(AGGREGATE_FLAGS) $(HOUSEHOLD_PAPER_DIR) \
		$(wildcard docs/results/lifelong_household_pinned/handcrafted_seed*)

# The offline study, small preset (and the weighting ablations), then their tables.
# STUDY_SEEDS=0,1,2 gives the preset's 3 trials (about 3x the time). At K = 200 the NSRT
# baseline is left out by default (its rejection sampler costs about 10 s a problem here);
# STUDY_K200_SAMPLERS=[uniform,nsrt,...] puts it back. The ablations run at ABLATION_K
# (ABLATION_K=50,200 for the preset's both).
STUDY_DIR ?= multirun/study_small
STUDY_SEEDS ?= 0
STUDY_K200_SAMPLERS ?= [uniform,specialized,generic,mixture,cd_generic,cd_mixture]
ABLATION_K ?= 50
study-small: setup
	rm -rf $(STUDY_DIR) $(STUDY_DIR)_ablations
	$(PY) -m tamp_ll.run -m experiment=offline study=small seed=$(STUDY_SEEDS) \
		offline.num_train_problems=50 hydra.sweep.dir=$(STUDY_DIR)/k50
	$(PY) -m tamp_ll.run -m experiment=offline study=small seed=$(STUDY_SEEDS) \
		offline.num_train_problems=200 'offline.eval_samplers=$(STUDY_K200_SAMPLERS)' \
		hydra.sweep.dir=$(STUDY_DIR)/k200
	$(PY) -m tamp_ll.analysis.offline_study $(AGGREGATE_FLAGS) $(STUDY_DIR)
	$(PY) -m tamp_ll.run -m experiment=offline study=ablations seed=$(STUDY_SEEDS) \
		offline.num_train_problems=$(ABLATION_K) hydra.sweep.dir=$(STUDY_DIR)_ablations
	$(PY) -m tamp_ll.analysis.offline_study $(AGGREGATE_FLAGS) $(STUDY_DIR)_ablations

# Results that accumulate (README, "Results that accumulate"): copy the small files of every
# finished job under RESULTS_FROM into docs/results/$(STUDY)/<job>/, and list which planned
# results of the study are done and which remain (plan: docs/results/$(STUDY)/expected.yaml).
# e.g. make results-collect STUDY=lifelong_small RESULTS_FROM=multirun/lifelong_small
STUDY ?= lifelong_small
RESULTS_FROM ?= multirun/$(STUDY)
results-collect: setup
	$(PY) -m tamp_ll.analysis.results collect $(RESULTS_FROM) docs/results/$(STUDY)

results-status: setup
	$(PY) -m tamp_ll.analysis.results status docs/results/$(STUDY) $(wildcard $(RESULTS_FROM))

# The generated results pages (docs/results/<study>/README.md from page.yaml, the claims index
# docs/results/README.md and the README's claims block), figures redrawn.
results-pages: setup
	$(PY) -m tamp_ll.analysis.pages --figures

# Re-plan a cheap prefix of every committed job at this checkout (tamp_ll/experiments/
# results_check.py: the first 3 problems of each lifelong stream, and of each offline job's
# uniform evaluation per domain) and list the jobs whose counts no longer reproduce.
results-check: setup
	PYTHONHASHSEED=0 $(PY) -m tamp_ll.experiments.results_check --out docs/results/results_check.md

# Keeps the tracked outputs/.gitkeep (the default run directories' parent).
clean:
	rm -rf $(VENV) multirun wandb build .pytest_cache .ruff_cache
	find outputs -mindepth 1 -not -name .gitkeep -delete 2>/dev/null || true
	find . -name __pycache__ -type d -prune -exec rm -rf {} +

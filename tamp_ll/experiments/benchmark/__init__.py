"""`experiment=benchmark`: how fast sampling, training and planning are (docs/performance.md).

Five sections (`benchmark.sections`), each timed on this machine, min over repeats:

- `uniform`: the uniform sampler's samples per second on books;
- `sampling`: learned us per candidate for each k (`benchmark.sampling_steps`) and batch size
  (`benchmark.batch_sizes`): the NumPy pass of one model, of the specialized + generic pair
  stacked, and the torch reference, against the matmul floor (the pass's matrix products
  alone, one `torch.mm` each);
- `training`: steps per second of one model through `fit_module` at the training batch size,
  split into Lightning's overhead and a plain loop's forward, backward and optimizer step;
- `side_by_side`: a small books bank (K = `benchmark.side_by_side_train_problems`) trained
  here, then uniform and the mixture (the run's `model.sampling_*`; optionally, with
  `benchmark.side_by_side_baseline`, also the 100-step torch sampler) plan the same
  evaluation problems;
- `household`: a small bank of one household family (`benchmark.household_family`, K =
  `benchmark.household_train_problems` solved by the hand-crafted sampler) trained here at
  the household budgets (B = 1,000, M = 10), then the hand-crafted sampler and the mixture
  at the bank's candidate batch and at `sampler.candidate_batch_size=auto` plan the same
  evaluation problems: samples, solved share, time per problem, and the candidate cache's
  candidates drawn, used and used / drawn (issue 33). It builds its own household domain
  and planner; every other section runs on books.

Writes benchmark.json and benchmark.md, and logs the table. One module per section
(uniform.py, sampling.py, training.py, side_by_side.py, household.py), the report in
table.py and what they share in base.py.
"""

from __future__ import annotations

import logging
import os
import time
from collections.abc import Callable
from typing import Any

import numpy as np
import torch
from omegaconf import DictConfig

from tamp_ll.core.io import write_json_atomic
from tamp_ll.core.seeding import seed_everything
from tamp_ll.experiments.benchmark.base import (
    NAVIGATE_SHAPE,
    benchmark_models,
    best_time,
    settings,
)
from tamp_ll.experiments.benchmark.household import (
    household,
    household_view,
    validate_household,
)
from tamp_ll.experiments.benchmark.sampling import matmul_floor, sampling_speed
from tamp_ll.experiments.benchmark.side_by_side import offline_view, plan_side, side_by_side
from tamp_ll.experiments.benchmark.table import benchmark_table
from tamp_ll.experiments.benchmark.training import (
    TRAIN_BATCHES_PER_EPOCH,
    plain_loop_step,
    training_matmul_floor,
    training_speed,
)
from tamp_ll.experiments.benchmark.uniform import UNIFORM_STREAM, uniform_speed
from tamp_ll.experiments.common import (
    ConfigError,
    RunContext,
    build_domain,
    build_model_config,
    build_trainer_settings,
    check_task_generation,
    container,
    positive_int,
)

# The runner's entry points (`settings`, `validate`, `run`) and, re-exported, every name the
# one-module benchmark had (each is defined once, in the module named above).
__all__ = [
    "BENCHMARK_DOMAIN",
    "NAVIGATE_SHAPE",
    "SECTIONS",
    "TRAIN_BATCHES_PER_EPOCH",
    "UNIFORM_STREAM",
    "benchmark_models",
    "benchmark_table",
    "best_time",
    "household",
    "household_view",
    "machine_info",
    "matmul_floor",
    "offline_view",
    "plain_loop_step",
    "plan_side",
    "run",
    "sampling_speed",
    "settings",
    "side_by_side",
    "training_matmul_floor",
    "training_speed",
    "uniform_speed",
    "validate",
]

log = logging.getLogger(__name__)
SECTIONS = ("uniform", "sampling", "training", "side_by_side", "household")
BENCHMARK_DOMAIN = "books"


def validate(cfg: DictConfig) -> None:
    """Sizes, sections and the books domain, before anything is timed (the household
    section's family and sizes too; its domain is its own, the run's stays books)."""
    if cfg.benchmark is None:
        raise ConfigError("experiment=benchmark needs the benchmark section")
    bench = settings(cfg)
    unknown = sorted(set(bench["sections"]) - set(SECTIONS))
    if unknown or not bench["sections"]:
        raise ConfigError(
            f"benchmark.sections must list some of {', '.join(SECTIONS)}, got {bench['sections']}"
        )
    for key in (
        "uniform_problems",
        "repeats",
        "train_steps",
        "train_batch_size",
        "side_by_side_train_problems",
        "side_by_side_eval_problems",
        "side_by_side_repeats",
    ):
        positive_int(cfg, f"benchmark.{key}")
    validate_household(cfg)
    for key in ("batch_sizes", "sampling_steps"):
        values = bench[key]
        if not values or any(
            not isinstance(v, int) or isinstance(v, bool) or v < 1 for v in values
        ):
            raise ConfigError(f"benchmark.{key} must be a non-empty list of positive integers")
    model = build_model_config(cfg)
    too_many = [k for k in bench["sampling_steps"] if k > model.num_diffusion_steps]
    if too_many:
        raise ConfigError(
            f"benchmark.sampling_steps {too_many} exceed model.num_diffusion_steps = "
            f"{model.num_diffusion_steps}"
        )
    domain = build_domain(cfg)
    if domain.name != BENCHMARK_DOMAIN:
        raise ConfigError(
            f"experiment=benchmark runs on books (the household section's family is "
            f"benchmark.household_family), got domain={domain.name}"
        )
    check_task_generation(domain)
    build_trainer_settings(cfg)


def run(cfg: DictConfig, ctx: RunContext) -> dict[str, Any]:
    """Time every section in `benchmark.sections`; write benchmark.json and benchmark.md."""
    seed_everything(ctx.seed, cfg.torch_threads)
    bench = settings(cfg)
    start = time.perf_counter()
    result: dict[str, Any] = {
        "experiment": "benchmark",
        "machine": machine_info(),
        "model": container(cfg.model),
        "benchmark": bench,
        **ctx.identity,
    }
    sections: dict[str, Callable[[], dict[str, Any]]] = {
        "uniform": lambda: uniform_speed(cfg, ctx),
        "sampling": lambda: sampling_speed(cfg),
        "training": lambda: training_speed(cfg),
        "side_by_side": lambda: side_by_side(cfg, ctx),
        "household": lambda: household(cfg, ctx),
    }
    for name in bench["sections"]:
        t0 = time.perf_counter()
        result[name] = sections[name]()
        result[name]["section_s"] = time.perf_counter() - t0
        log.info("benchmark %s done in %.0f s", name, result[name]["section_s"])
        write_json_atomic(ctx.run_dir / "benchmark.json", result)
    result["wall_time_s"] = time.perf_counter() - start
    result["machine"]["load_average_end"] = list(os.getloadavg())
    table = benchmark_table(result)
    (ctx.run_dir / "benchmark.md").write_text(table + "\n")
    write_json_atomic(ctx.run_dir / "benchmark.json", result)
    log.info("benchmark (%.0f s):\n%s", result["wall_time_s"], table)
    return result


def machine_info() -> dict[str, Any]:
    """Cores, threads and the load at the start (timings on a busy machine are noisy)."""
    return {
        "cpu_count": os.cpu_count(),
        "torch_threads": torch.get_num_threads(),
        "torch": torch.__version__,
        "numpy": np.__version__,
        "load_average_start": list(os.getloadavg()),
    }

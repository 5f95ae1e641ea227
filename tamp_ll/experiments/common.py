"""Pieces every experiment shares: building from config, seeding, run-directory outputs."""

from __future__ import annotations

import inspect
import json
import random
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from omegaconf import DictConfig, OmegaConf
from tqdm import tqdm

from tamp_ll.core.interfaces import Domain, Sampler
from tamp_ll.core.settings import settings_from
from tamp_ll.core.structs import Task
from tamp_ll.planning.sesame import PlannerConfig, PlannerConfigError, PlanResult, SeSamEPlanner


class ConfigError(ValueError):
    """A configuration value that cannot work; reported as one line, exit code 2."""


def _instantiate(node: DictConfig, what: str, **kwargs: Any) -> Any:
    from hydra.errors import InstantiationException
    from hydra.utils import instantiate

    try:
        return instantiate(node, **kwargs)
    except InstantiationException as exc:
        # Hydra wraps the constructor's exception; report that one, on one line.
        cause = exc.__cause__ if exc.__cause__ is not None else exc
        message = " ".join(str(cause).split())
        raise ConfigError(f"bad {what} config: {message}") from exc


def build_domain(cfg: DictConfig) -> Domain:
    """Instantiate `cfg.domain`."""
    return _instantiate(cfg.domain, "domain")


def build_sampler(cfg: DictConfig, domain: Domain, **kwargs: Any) -> Sampler:
    """Instantiate `cfg.sampler`, handing it the domain when its constructor takes one."""
    from hydra.utils import get_class

    target = get_class(cfg.sampler._target_)
    if "domain" in inspect.signature(target).parameters:
        kwargs["domain"] = domain
    return _instantiate(cfg.sampler, "sampler", **kwargs)


def build_trainer_settings(cfg: DictConfig):  # noqa: ANN201 - TrainerSettings (imports torch)
    """`cfg.trainer` as validated settings."""
    from tamp_ll.learning.fitting import TrainerSettings

    try:
        return settings_from(
            TrainerSettings, OmegaConf.to_container(cfg.trainer, resolve=True), "trainer"
        )
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"bad trainer config: {exc}") from exc


def build_planner_config(cfg: DictConfig) -> PlannerConfig:
    """Validated planner settings from `cfg.planner`."""
    values = OmegaConf.to_container(cfg.planner, resolve=True)
    assert isinstance(values, dict)
    try:
        return settings_from(PlannerConfig, values, "planner")
    except (PlannerConfigError, ValueError, TypeError) as exc:
        raise ConfigError(str(exc)) from exc


def positive_int(cfg: DictConfig, key: str) -> int:
    """Read a config key that must be a positive integer."""
    value = OmegaConf.select(cfg, key)
    if not isinstance(value, int) or isinstance(value, bool) or value <= 0:
        raise ConfigError(f"{key} must be a positive integer, got {value!r}")
    return value


def seed_everything(seed: int, torch_threads: int | None = None) -> None:
    """Seed Python, NumPy and torch from one integer (and cap torch's intra-op threads)."""
    import torch

    random.seed(seed)
    np.random.seed(seed % 2**32)
    torch.manual_seed(seed)
    if torch_threads:
        # The reverse process is a chain of tiny matrix products: extra threads only add
        # synchronization, and they fight parallel Hydra jobs for the cores.
        torch.set_num_threads(int(torch_threads))


def problem_rngs(
    seed: int, index: int, stream: int = 0
) -> tuple[np.random.Generator, np.random.Generator]:
    """(task generator rng, planner rng) for problem `index`: same seed, same problems."""
    return (
        np.random.default_rng([seed, stream, index, 0]),
        np.random.default_rng([seed, stream, index, 1]),
    )


def problem_record(index: int, domain_name: str, result: PlanResult) -> dict[str, Any]:
    """One `metrics.jsonl` line."""
    return {
        "index": index,
        "domain": domain_name,
        "solved": result.solved,
        "num_samples": result.num_samples,
        "num_samples_drawn": result.num_samples_drawn,
        "plan_length": result.plan_length,
        "num_skeletons": result.num_skeletons,
        "failure_reason": result.failure_reason,
        "source_counts": result.source_counts,
        "timings": result.timings.as_dict(),
    }


@dataclass
class MetricsWriter:
    """Appends one JSON line per problem and flushes it at once."""

    path: Path

    def __post_init__(self) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._file = self.path.open("a")

    def write(self, record: dict[str, Any]) -> None:
        """Append and flush one record."""
        self._file.write(json.dumps(record, sort_keys=True) + "\n")
        self._file.flush()

    def close(self) -> None:
        """Close the file."""
        self._file.close()


def plan_problems(
    planner: SeSamEPlanner,
    domain: Domain,
    sampler: Sampler,
    seed: int,
    indices: Iterable[int],
    stream: int,
    writer: MetricsWriter | None = None,
    logger: Any = None,
    render_dir: Path | None = None,
    render_plans: int = 0,
    desc: str = "plan",
    progress: bool = True,
    on_result: Callable[[int, Task, PlanResult], None] | None = None,
) -> tuple[list[dict[str, Any]], list[str]]:
    """Plan the problems of one seeded stream; returns (records, rendered image names)."""
    records: list[dict[str, Any]] = []
    images: list[str] = []
    indices = list(indices)
    bar = tqdm(indices, desc=desc, disable=not progress)
    for index in bar:
        task_rng, plan_rng = problem_rngs(seed, index, stream)
        task = domain.sample_task(task_rng)
        result = planner.solve(task, sampler, plan_rng)
        record = problem_record(index, task.domain or domain.name, result)
        records.append(record)
        if writer is not None:
            writer.write(record)
        if logger is not None:
            logger.log(record, step=len(records) - 1)
        if on_result is not None:
            on_result(index, task, result)
        if render_dir is not None and result.solved and len(images) < render_plans:
            image = render_dir / f"plan_{index:04d}.png"
            domain.render(task.init, image, result.plan_steps)
            images.append(image.name)
        solved = sum(r["solved"] for r in records)
        bar.set_postfix(solved=f"{solved}/{len(records)}", samples=record["num_samples"])
    return records, images


def summarize(records: Iterable[dict[str, Any]], wall_time_s: float) -> dict[str, Any]:
    """Aggregate per-problem records into the summary every experiment writes."""
    records = list(records)
    solved = [r for r in records if r["solved"]]
    drawn = sum(r["num_samples_drawn"] for r in records)
    phases = ("task_planning_s", "sampling_s", "simulation_s", "bookkeeping_s", "total_s")
    time_totals = {p: sum(r["timings"][p] for r in records) for p in phases}
    planning_time = time_totals["total_s"]
    return {
        "num_problems": len(records),
        "num_solved": len(solved),
        "solve_rate": len(solved) / len(records) if records else 0.0,
        "mean_samples_per_solved": (
            float(np.mean([r["num_samples"] for r in solved])) if solved else None
        ),
        "median_samples_per_solved": (
            float(np.median([r["num_samples"] for r in solved])) if solved else None
        ),
        "total_samples": sum(r["num_samples"] for r in records),
        "total_samples_drawn": drawn,
        "wall_time_s": wall_time_s,
        "planning_time_s": planning_time,
        "samples_per_second": drawn / planning_time if planning_time > 0 else None,
        "time_breakdown_s": {p[:-2]: time_totals[p] for p in phases[:-1]},
        "mean_time_per_problem_s": planning_time / len(records) if records else None,
    }


def build_logger(cfg: DictConfig, run_dir: Path):  # noqa: ANN201 - ExperimentLogger
    """Instantiate `cfg.logger` into the run directory and start it with the run config."""
    logger = _instantiate(cfg.logger, "logger", run_dir=str(run_dir))
    logger.start(OmegaConf.to_container(cfg, resolve=True))
    return logger

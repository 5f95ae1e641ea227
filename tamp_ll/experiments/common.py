"""Pieces every experiment shares: the run context, building from config, validation, outputs."""

from __future__ import annotations

import json
import math
import os
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from omegaconf import DictConfig, OmegaConf
from tqdm import tqdm

from tamp_ll.config.loading import (  # noqa: F401 - re-exported for experiments
    ConfigError,
    build_domain,
    instantiate,
    load_domain,
    load_option,
    typed_node,
)
from tamp_ll.core import interrupts
from tamp_ll.core.interfaces import Domain, Sampler
from tamp_ll.core.seeding import MAX_SEED, problem_rngs
from tamp_ll.core.settings import settings_from
from tamp_ll.core.structs import Task
from tamp_ll.planning.sesame import PlannerConfig, PlannerConfigError, PlanResult, SeSamEPlanner

if TYPE_CHECKING:  # imported where used: torch and Lightning load only when needed
    from tamp_ll.experiments.loggers import RunLogger
    from tamp_ll.learning.aux_norm import AuxNormSettings
    from tamp_ll.models.config import DiffusionConfig, NSRTConfig, TrainerSettings


class RunInterrupted(KeyboardInterrupt):
    """Ctrl-C or SIGTERM; the message says how far the run got and where its results are."""


@dataclass(frozen=True)
class RunContext:
    """Where a run writes, and the identity every record carries."""

    run_dir: Path
    run_id: str
    seed: int
    resume: bool = False
    choices: dict[str, str] = field(default_factory=dict)  # config-group options (sampler=...)

    @property
    def identity(self) -> dict[str, Any]:
        """The fields every metrics record and summary carries."""
        return {"run_id": self.run_id, "seed": self.seed}


# ----- building from config ---------------------------------------------------------------
def build_sampler(node: Any, domain: Domain, **kwargs: Any) -> Sampler:
    """Instantiate a sampler node, handing it the domain when its constructor takes one."""
    import inspect

    from hydra.utils import get_class

    target = get_class(node["_target_"])
    if "domain" in inspect.signature(target).parameters:
        kwargs["domain"] = domain
    return instantiate(node, "sampler", **kwargs)


def container(node: Any) -> dict[str, Any]:
    """A config node as a plain dict (resolved)."""
    if isinstance(node, DictConfig):
        value = OmegaConf.to_container(node, resolve=True)
        assert isinstance(value, dict)
        return value
    return dict(node)


def build_planner_config(cfg: DictConfig) -> PlannerConfig:
    """Validated planner settings from `cfg.planner`."""
    try:
        return settings_from(PlannerConfig, container(cfg.planner), "planner")
    except (PlannerConfigError, ValueError, TypeError) as exc:
        raise ConfigError(str(exc)) from exc


def build_model_config(cfg: DictConfig) -> DiffusionConfig:
    """Validated diffusion settings from `cfg.model`."""
    from tamp_ll.models.config import DiffusionConfig

    try:
        return settings_from(DiffusionConfig, container(cfg.model), "model")
    except (ValueError, TypeError) as exc:
        raise ConfigError(str(exc)) from exc


def build_nsrt_config(cfg: DictConfig) -> NSRTConfig:
    """Validated NSRT settings from `cfg.nsrt`."""
    from tamp_ll.models.config import NSRTConfig

    try:
        return settings_from(NSRTConfig, container(cfg.nsrt), "nsrt")
    except (ValueError, TypeError) as exc:
        raise ConfigError(str(exc)) from exc


def build_trainer_settings(cfg: DictConfig) -> TrainerSettings:
    """Validated `cfg.trainer`."""
    from tamp_ll.models.config import TrainerSettings

    try:
        return settings_from(TrainerSettings, container(cfg.trainer), "trainer")
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"bad trainer config: {exc}") from exc


def build_aux_norm_settings(cfg: DictConfig) -> AuxNormSettings:
    """`cfg.aux_norm` without the cache location, validated."""
    from tamp_ll.learning.aux_norm import AuxNormSettings

    values = {k: v for k, v in container(cfg.aux_norm).items() if k != "cache_dir"}
    try:
        return settings_from(AuxNormSettings, values, "aux_norm")
    except (TypeError, ValueError) as exc:
        raise ConfigError(str(exc)) from exc


def build_logger(cfg: DictConfig, run_dir: Path) -> RunLogger:
    """The configured Lightning logger in the run directory, wrapped as a RunLogger."""
    from tamp_ll.experiments.loggers import RunLogger

    logger = RunLogger(instantiate(cfg.logger, "logger", save_dir=str(run_dir)))
    logger.log_config(container(cfg))
    return logger


def positive_int(cfg: DictConfig, key: str, minimum: int = 1) -> int:
    """Read a config key that must be an integer of at least `minimum`."""
    value = OmegaConf.select(cfg, key)
    if not isinstance(value, int) or isinstance(value, bool) or value < minimum:
        kind = "a positive integer" if minimum == 1 else f"an integer >= {minimum}"
        raise ConfigError(f"{key} must be {kind}, got {value!r}")
    return value


def positive_float(cfg: DictConfig, key: str) -> float:
    """Read a config key that must be a positive finite number."""
    value = OmegaConf.select(cfg, key)
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ConfigError(f"{key} must be a positive finite number, got {value!r}")
    if value <= 0:
        raise ConfigError(f"{key} must be a positive finite number, got {value!r}")
    return float(value)


# ----- validation -------------------------------------------------------------------------
def check_task_generation(domain: Domain, what: str = "domain") -> None:
    """Generate one problem (of each suite member): infeasible sizes fail here, fast."""
    members = getattr(domain, "members", None)
    try:
        if members:
            for name in members:
                domain.sample_task_from(name, np.random.default_rng(0))
        else:
            domain.sample_task(np.random.default_rng(0))
    except (RuntimeError, ValueError) as exc:
        raise ConfigError(f"bad {what} config: {exc}") from exc


def validate_common(cfg: DictConfig) -> None:
    """Checks every experiment shares: seed, threads, budgets, models, logger, domain."""
    check_int64(OmegaConf.to_container(cfg, resolve=True))
    seed = cfg.seed
    if not 0 <= seed <= MAX_SEED:
        raise ConfigError(f"seed must be an integer in [0, 2**63 - 1], got {seed}")
    if cfg.torch_threads is not None and cfg.torch_threads < 1:
        raise ConfigError(
            f"torch_threads must be a positive integer or null, got {cfg.torch_threads}"
        )
    positive_int(cfg, "num_problems")
    positive_int(cfg, "render_plans", minimum=0)
    build_planner_config(cfg)
    build_model_config(cfg)
    build_nsrt_config(cfg)
    build_trainer_settings(cfg)
    build_aux_norm_settings(cfg)
    check_writable_dir(str(cfg.aux_norm.cache_dir), "aux_norm.cache_dir")
    typed_node(cfg.strategy, "strategy")
    validate_logger(cfg)


INT64 = (-(2**63), 2**63 - 1)  # numpy and torch index with 64-bit integers


def check_int64(node: Any, path: str = "") -> None:
    """Every integer setting fits in 64 bits (larger ones overflow deep inside a run)."""
    if isinstance(node, dict):
        for key, value in node.items():
            check_int64(value, f"{path}.{key}" if path else str(key))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            check_int64(value, f"{path}[{i}]")
    elif isinstance(node, int) and not INT64[0] <= node <= INT64[1]:
        raise ConfigError(f"{path}={node} is too large: integers must fit in 64 bits")


def check_writable_dir(value: str, key: str) -> None:
    """A directory the run will create or write into can be: probed with a temporary dir."""
    import tempfile

    if not value.strip():
        raise ConfigError(f"{key} is empty: name a directory")
    path = Path(value)
    existing = next(p for p in [path, *path.absolute().parents] if p.exists())
    if not existing.is_dir():
        raise ConfigError(f"{key}={value}: {existing} is not a directory")
    try:
        os.rmdir(tempfile.mkdtemp(dir=existing, prefix=".tamp_ll-probe-"))
    except OSError as exc:
        raise ConfigError(
            f"{key}={value} is not writable: creating a directory in {existing} fails "
            f"({exc.strerror})"
        ) from exc


def validate_logger(cfg: DictConfig) -> None:
    """The logger's target exists and its settings make sense (nothing is started)."""
    from tamp_ll.core.wandb_mode import LoggerConfigError, check_wandb_mode

    typed_node(cfg.logger, "logger")
    target = str(cfg.logger.get("_target_", ""))
    if target.endswith("wandb_logger"):
        try:
            check_wandb_mode(str(cfg.logger.get("mode", "offline")))
        except LoggerConfigError as exc:
            raise ConfigError(str(exc)) from exc


# ----- planning and records ---------------------------------------------------------------
def problem_record(index: int, domain_name: str, result: PlanResult) -> dict[str, Any]:
    """One `metrics.jsonl` line (experiments add the run's identity)."""
    return {
        "index": index,
        "domain": domain_name,
        "solved": result.solved,
        "num_samples": result.num_samples,
        "num_samples_drawn": result.num_samples_drawn,
        "num_sampler_calls": len(result.attempts),
        "plan_length": result.plan_length,
        "num_skeletons": result.num_skeletons,
        "failure_reason": result.failure_reason,
        "source_counts": result.source_counts,
        "timings": result.timings.as_dict(),
    }


class MetricsWriter:
    """Appends one JSON line per record and flushes it at once."""

    def __init__(self, path: Path, identity: dict[str, Any] | None = None) -> None:
        self.path = path
        self.identity = dict(identity or {})
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._file = self.path.open("a")

    def write(self, record: dict[str, Any]) -> None:
        """Append and flush one record (with the run's identity)."""
        self._file.write(json.dumps({**record, **self.identity}, sort_keys=True) + "\n")
        self._file.flush()

    def close(self) -> None:
        """Close the file."""
        self._file.close()

    def __enter__(self) -> MetricsWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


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
    records: list[dict[str, Any]] | None = None,
) -> tuple[list[dict[str, Any]], list[str]]:
    """Plan the problems of one seeded stream; returns (records, rendered image names).

    `records`, when given, is filled as problems finish, so a caller interrupted midway
    still has what finished.
    """
    records = [] if records is None else records
    images: list[str] = []
    indices = list(indices)
    can_render = render_dir is not None and domain.can_render
    bar = tqdm(indices, desc=desc, disable=not progress)
    for index in bar:
        # A Ctrl-C waits for the end of the problem's bookkeeping (or the planner's next
        # sampler call): `records` and the files never disagree on what finished.
        with interrupts.deferred():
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
            if can_render and result.solved and len(images) < render_plans:
                assert render_dir is not None
                image = render_dir / f"plan_{index:04d}.png"
                domain.render(task.init, image, result.plan_steps)
                images.append(image.name)
        solved = sum(r["solved"] for r in records)
        bar.set_postfix(solved=f"{solved}/{len(records)}", samples=record["num_samples"])
    return records, images


def summarize(
    records: Iterable[dict[str, Any]], wall_time_s: float | None = None
) -> dict[str, Any]:
    """Aggregate per-problem records into the summary every experiment writes.

    `wall_time_s` None: the records' summed planning time (problems planned back to back).

    The headline number, as in the paper, is `mean_samples_per_attempted`: samples per
    attempted problem with an unsolved problem charged B.
    """
    records = list(records)
    solved = [r for r in records if r["solved"]]
    drawn = sum(r["num_samples_drawn"] for r in records)
    phases = ("task_planning_s", "sampling_s", "simulation_s", "bookkeeping_s", "total_s")
    time_totals = {p: sum(r["timings"][p] for r in records) for p in phases}
    planning_time = time_totals["total_s"]
    total = sum(r["num_samples"] for r in records)
    calls = sum(r.get("num_sampler_calls", r["num_samples_drawn"]) for r in records)
    return {
        "num_problems": len(records),
        "num_solved": len(solved),
        "solve_rate": len(solved) / len(records) if records else 0.0,
        "mean_samples_per_attempted": total / len(records) if records else None,
        "mean_samples_per_solved": (
            float(np.mean([r["num_samples"] for r in solved])) if solved else None
        ),
        "median_samples_per_solved": (
            float(np.median([r["num_samples"] for r in solved])) if solved else None
        ),
        "total_samples": total,
        "total_samples_drawn": drawn,
        "wall_time_s": planning_time if wall_time_s is None else wall_time_s,
        "planning_time_s": planning_time,
        "samples_per_second": drawn / planning_time if planning_time > 0 else None,
        "us_per_simulated_sample": (1e6 * time_totals["simulation_s"] / calls if calls else None),
        "time_breakdown_s": {p[:-2]: time_totals[p] for p in phases[:-1]},
        "mean_time_per_problem_s": planning_time / len(records) if records else None,
    }

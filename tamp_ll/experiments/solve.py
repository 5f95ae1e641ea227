"""`experiment=solve`: plan fresh problems with a fixed sampler and record what it cost."""

from __future__ import annotations

import logging
import time
from typing import Any

from omegaconf import DictConfig

from tamp_ll.core.io import outputs_line, write_json_atomic
from tamp_ll.core.seeding import seed_everything
from tamp_ll.experiments.common import (
    ConfigError,
    MetricsWriter,
    RunContext,
    RunInterrupted,
    build_domain,
    build_logger,
    build_planner_config,
    build_sampler,
    check_task_generation,
    container,
    plan_problems,
    summarize,
)
from tamp_ll.experiments.verify import PLANS_FILE, plan_entry
from tamp_ll.models.bank import CheckpointError
from tamp_ll.planning.sesame import SeSamEPlanner
from tamp_ll.samplers.base import LearnedSampler

log = logging.getLogger(__name__)
SOLVE_STREAM = 0  # the problem stream of a solve run (lifelong streams number their own)
OUTPUTS = ("metrics.jsonl", "plans.jsonl", "summary.json", "plan_*.png", "metrics.csv", "wandb")


def make_sampler(cfg: DictConfig, domain: Any) -> Any:
    """The configured sampler; a learned one must come with a bank checkpoint."""
    try:
        sampler = build_sampler(cfg.sampler, domain)
    except CheckpointError as exc:
        raise ConfigError(f"bad sampler config: {exc}") from exc
    if isinstance(sampler, LearnedSampler):
        if sampler.bank is None:
            raise ConfigError(
                "this sampler needs a trained bank: sampler.checkpoint=<run dir of "
                "experiment=offline>/bank.pt"
            )
        try:  # the run's k, eta, backend and batch size, not the checkpoint's
            sampler.use_sampling_settings(container(cfg.model))
        except ValueError as exc:
            raise ConfigError(f"bad model sampling settings: {exc}") from exc
    return sampler


def validate(cfg: DictConfig) -> None:
    """Domain, sampler (and its checkpoint) and the trainer group, before anything runs."""
    domain = build_domain(cfg)
    check_task_generation(domain)
    make_sampler(cfg, domain)
    if container(cfg.trainer).get("accelerator") not in ("cpu", "auto"):
        raise ConfigError(
            f"experiment=solve fits no model: trainer={cfg.trainer.accelerator} has no effect"
        )


def run(cfg: DictConfig, ctx: RunContext) -> dict[str, Any]:
    """Plan `num_problems` problems; write metrics.jsonl, plans.jsonl, summary.json, plan PNGs."""
    planner_config = build_planner_config(cfg)
    domain = build_domain(cfg)
    sampler = make_sampler(cfg, domain)
    # A sampler without models (uniform, hand-crafted) never imports torch.
    seed_everything(ctx.seed, cfg.torch_threads, torch_too=isinstance(sampler, LearnedSampler))
    planner = SeSamEPlanner(domain, planner_config)
    logger = build_logger(cfg, ctx.run_dir)
    start = time.perf_counter()
    records: list[dict[str, Any]] = []
    images: list[str] = []
    summary: dict[str, Any] = {}
    status = "success"
    try:
        with (
            MetricsWriter(ctx.run_dir / "metrics.jsonl", ctx.identity) as writer,
            MetricsWriter(ctx.run_dir / PLANS_FILE) as plans,
        ):

            def store_plan(index: int, task: Any, result: Any) -> None:
                # experiment=verify re-executes these from their params.
                if result.solved:  # seed and stream: verify regenerates the task to compare
                    plans.write(
                        {
                            **plan_entry(index, domain, task, result),
                            "seed": ctx.seed,
                            "stream": SOLVE_STREAM,
                        }
                    )

            _, images = plan_problems(
                planner,
                domain,
                sampler,
                ctx.seed,
                range(cfg.num_problems),
                stream=SOLVE_STREAM,
                writer=writer,
                logger=logger,
                render_dir=ctx.run_dir,
                render_plans=int(cfg.render_plans),
                desc=f"solve {domain.name}",
                progress=bool(cfg.progress),
                on_result=store_plan,
                records=records,
            )
    except KeyboardInterrupt as exc:
        status = "interrupted"
        summary = _summary(cfg, ctx, domain, sampler, planner, records, images, start)
        summary["interrupted"] = True
        write_json_atomic(ctx.run_dir / "summary.json", summary)
        raise RunInterrupted(
            f"interrupted after {len(records)} of {cfg.num_problems} problems; "
            f"partial results in {ctx.run_dir}"
        ) from exc
    finally:
        logger.log_summary(summary) if summary else None
        logger.finish(status)
    summary = _summary(cfg, ctx, domain, sampler, planner, records, images, start)
    write_json_atomic(ctx.run_dir / "summary.json", summary)
    log.info(
        "solved %d/%d, %.1f samples per attempted problem, %.0f samples/s",
        summary["num_solved"],
        summary["num_problems"],
        summary["mean_samples_per_attempted"] or float("nan"),
        summary["samples_per_second"] or float("nan"),
    )
    log.info("%s", outputs_line(ctx.run_dir, OUTPUTS))
    return summary


def _summary(cfg, ctx, domain, sampler, planner, records, images, start) -> dict[str, Any]:
    summary = summarize(records, time.perf_counter() - start)
    summary.update(
        experiment="solve",
        domain=domain.name,
        sampler=sampler.describe(),
        planner=planner.config.__dict__,
        plan_images=images,
        skeleton_cache={"hits": planner.cache.hits, "misses": planner.cache.misses},
        **ctx.identity,
    )
    return summary

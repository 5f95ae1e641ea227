"""`experiment=solve`: plan fresh problems with a fixed sampler and record what it cost."""

from __future__ import annotations

import logging
import time
from pathlib import Path
from typing import Any

from omegaconf import DictConfig

from tamp_ll.core.io import write_json_atomic
from tamp_ll.experiments.common import (
    MetricsWriter,
    build_domain,
    build_logger,
    build_planner_config,
    build_sampler,
    plan_problems,
    positive_int,
    seed_everything,
    summarize,
)
from tamp_ll.planning.sesame import SeSamEPlanner

log = logging.getLogger(__name__)


def run(cfg: DictConfig, run_dir: Path) -> dict[str, Any]:
    """Plan `num_problems` problems; write metrics.jsonl, summary.json and plan PNGs."""
    num_problems = positive_int(cfg, "num_problems")
    planner_config = build_planner_config(cfg)
    domain = build_domain(cfg)
    sampler = build_sampler(cfg, domain)
    seed = int(cfg.seed)
    seed_everything(seed, cfg.torch_threads)
    planner = SeSamEPlanner(domain, planner_config)
    logger = build_logger(cfg, run_dir)
    writer = MetricsWriter(run_dir / "metrics.jsonl")
    start = time.perf_counter()
    try:
        records, images = plan_problems(
            planner,
            domain,
            sampler,
            seed,
            range(num_problems),
            stream=0,
            writer=writer,
            logger=logger,
            render_dir=run_dir,
            render_plans=int(cfg.render_plans),
            desc=f"solve {domain.name}",
            progress=bool(cfg.progress),
        )
        summary = summarize(records, time.perf_counter() - start)
        summary.update(
            experiment="solve",
            domain=domain.name,
            sampler=sampler.describe(),
            seed=seed,
            planner=planner_config.__dict__,
            plan_images=images,
            skeleton_cache={"hits": planner.cache.hits, "misses": planner.cache.misses},
        )
        write_json_atomic(run_dir / "summary.json", summary)
        logger.log_summary(summary)
    finally:
        writer.close()
        logger.finish()
    log.info(
        "solved %d/%d, %.1f samples per solved problem, %.0f samples/s",
        summary["num_solved"],
        summary["num_problems"],
        summary["mean_samples_per_solved"] or float("nan"),
        summary["samples_per_second"] or float("nan"),
    )
    return summary

"""`experiment=solve`: plan fresh problems with a fixed sampler and record what it cost."""

from __future__ import annotations

import logging
import time
from pathlib import Path
from typing import Any

from omegaconf import DictConfig
from tqdm import tqdm

from tamp_ll.experiments.common import (
    MetricsWriter,
    build_domain,
    build_logger,
    build_planner_config,
    build_sampler,
    positive_int,
    problem_record,
    problem_rngs,
    seed_everything,
    summarize,
    write_json_atomic,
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
    seed_everything(seed)
    planner = SeSamEPlanner(domain, planner_config)
    logger = build_logger(cfg, run_dir)
    writer = MetricsWriter(run_dir / "metrics.jsonl")
    records, images = [], []
    start = time.perf_counter()
    try:
        bar = tqdm(range(num_problems), desc=f"solve {domain.name}", disable=not cfg.progress)
        for index in bar:
            task_rng, plan_rng = problem_rngs(seed, index)
            task = domain.sample_task(task_rng)
            result = planner.solve(task, sampler, plan_rng)
            record = problem_record(index, task.domain or domain.name, result)
            records.append(record)
            writer.write(record)
            logger.log(record, step=index)
            if result.solved and len(images) < int(cfg.render_plans):
                image = run_dir / f"plan_{index:04d}.png"
                domain.render(task.init, image, result.plan_steps)
                images.append(image.name)
            solved = sum(r["solved"] for r in records)
            bar.set_postfix(solved=f"{solved}/{len(records)}", samples=record["num_samples"])
        summary = summarize(records, time.perf_counter() - start)
        summary.update(
            experiment="solve",
            domain=domain.name,
            sampler=type(sampler).__name__,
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

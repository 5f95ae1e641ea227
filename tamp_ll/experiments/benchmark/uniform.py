"""`uniform`: the uniform sampler's samples per second on books."""

from __future__ import annotations

from typing import Any

from omegaconf import DictConfig

from tamp_ll.experiments.common import RunContext, container, summarize

UNIFORM_STREAM = 3  # problems of the uniform section (the side-by-side uses offline's streams)


def uniform_speed(cfg: DictConfig, ctx: RunContext) -> dict[str, Any]:
    """The uniform sampler on `benchmark.uniform_problems` books problems."""
    from tamp_ll.experiments.offline import UNIFORM_SAMPLER
    from tamp_ll.experiments.parallel import PlanRecipe, plan_indices

    recipe = PlanRecipe(
        domain=container(cfg.domain),
        sampler=UNIFORM_SAMPLER,
        planner=container(cfg.planner),
        torch_threads=cfg.torch_threads,
    )
    outcomes = plan_indices(
        recipe, ctx.seed, UNIFORM_STREAM, range(int(cfg.benchmark.uniform_problems))
    )
    records = [o.record for o in outcomes]
    summary = summarize(records, sum(r["timings"]["total_s"] for r in records))
    calls = sum(r["num_sampler_calls"] for r in records)
    return {
        "num_problems": summary["num_problems"],
        "solve_rate": summary["solve_rate"],
        "samples_per_second": summary["samples_per_second"],
        "us_per_draw": 1e6 * summary["time_breakdown_s"]["sampling"] / max(calls, 1),
        "us_per_simulated_sample": summary["us_per_simulated_sample"],
        "mean_time_per_problem_s": summary["mean_time_per_problem_s"],
    }

"""`side_by_side`: a small books bank (K = `benchmark.side_by_side_train_problems`) trained
here, then uniform and the mixture (the run's `model.sampling_*`; optionally, with
`benchmark.side_by_side_baseline`, also the 100-step torch sampler) plan the same evaluation
problems."""

from __future__ import annotations

import time
from typing import Any

import numpy as np
from omegaconf import DictConfig, OmegaConf

from tamp_ll.experiments.benchmark.base import settings
from tamp_ll.experiments.common import (
    RunContext,
    build_domain,
    build_planner_config,
    build_sampler,
    container,
    summarize,
)


def side_by_side(cfg: DictConfig, ctx: RunContext) -> dict[str, Any]:
    """A small books bank, then uniform and the mixture on the same evaluation problems.

    The bank is collected and fitted as `experiment=offline` does (its `train_banks`); the
    samplers then plan offline's evaluation stream, so the problems are those of an offline
    run with the same seed.
    """
    from tamp_ll.experiments import offline
    from tamp_ll.models.sampling import apply_sampling_settings

    bench = settings(cfg)
    study = offline_view(cfg, bench)
    build_planner_config(study)
    domain = build_domain(study)
    members = offline.members_of(study, domain)
    nodes = {name: container(offline.sampler_node(name)) for name in ("uniform", "mixture")}
    samplers = {name: build_sampler(node, domain) for name, node in nodes.items()}
    # The outcome-aware weighting beside the paper's, on the same bank and problems.
    nodes["mixture_competence"] = container(offline.sampler_node("mixture@competence"))
    summary: dict[str, Any] = {}
    t0 = time.perf_counter()
    banks = offline.train_banks(study, members, samplers, ctx.seed, ctx.run_dir, summary)
    train_s = time.perf_counter() - t0
    bank = banks[members[0][0]]
    # (name, sampler config, sampling overrides, sampler overrides); timed `repeats` times,
    # interleaved, so a slow minute of a shared machine hits every sampler alike.
    runs: list[tuple[str, str, dict[str, Any], dict[str, Any]]] = [
        ("uniform", "uniform", {}, {}),
        ("mixture", "mixture", {}, {}),
        ("mixture_reuse", "mixture", {}, {"reuse_unchosen": True}),
        ("mixture_competence", "mixture_competence", {}, {}),
    ]
    results: dict[str, dict[str, Any]] = {}
    times: dict[str, list[float]] = {name: [] for name, *_ in runs}
    for repeat in range(int(bench["side_by_side_repeats"])):
        for name, entry, _, node_overrides in runs:
            stats = plan_side(
                study, ctx, name, {**nodes[entry], **node_overrides},
                bank if entry != "uniform" else None, write=repeat == 0,
            )  # fmt: skip
            times[name].append(stats["mean_time_per_problem_s"])
            results.setdefault(name, stats)
    if bench["side_by_side_baseline"]:
        # The sampler before few-step sampling: k = T ancestral steps through torch (once).
        reference = {
            "sampling_steps": int(cfg.model.num_diffusion_steps),
            "sampling_eta": 1.0,
            "sampling_backend": "torch",
        }
        sampling = apply_sampling_settings(bank, {**container(cfg.model), **reference})
        results["mixture_reference"] = plan_side(
            study, ctx, "mixture_reference", nodes["mixture"], bank
        )
        results["mixture_reference"]["sampling_settings"] = sampling
        results["mixture_reference"]["reverse_steps"] = bank.config.reverse_steps
        times["mixture_reference"] = [results["mixture_reference"]["mean_time_per_problem_s"]]
        apply_sampling_settings(bank, container(cfg.model))
    for name, stats in results.items():
        stats["time_per_problem_s_repeats"] = times[name]
        stats["median_time_per_problem_s"] = float(np.median(times[name]))
        if name != "uniform":
            stats.setdefault("reverse_steps", bank.config.reverse_steps)
    uniform = results["uniform"]["median_time_per_problem_s"]
    return {
        "train_problems": int(bench["side_by_side_train_problems"]),
        "eval_problems": int(bench["side_by_side_eval_problems"]),
        "repeats": int(bench["side_by_side_repeats"]),
        "train": summary.get("train", {}),
        "train_s": train_s,
        "samplers": results,
        "time_ratio_mixture_over_uniform": results["mixture"]["median_time_per_problem_s"]
        / uniform,
        "time_ratio_mixture_reuse_over_uniform": results["mixture_reuse"][
            "median_time_per_problem_s"
        ]
        / uniform,
        "time_ratio_competence_over_geometric": results["mixture_competence"][
            "median_time_per_problem_s"
        ]
        / results["mixture"]["median_time_per_problem_s"],
    }


def plan_side(
    study: DictConfig,
    ctx: RunContext,
    name: str,
    node: dict[str, Any],
    bank: Any,
    write: bool = True,
) -> dict[str, Any]:
    """One sampler on the evaluation problems: summary, draw costs, candidate-cache counts."""
    from tamp_ll.experiments.common import MetricsWriter
    from tamp_ll.experiments.offline import EVAL_STREAM
    from tamp_ll.experiments.parallel import PlanRecipe, build, plan_indices
    from tamp_ll.samplers.competence import outcome_weighting
    from tamp_ll.samplers.usage import candidate_usage

    recipe = PlanRecipe(
        domain=container(study.domain),
        sampler=node,
        planner=container(study.planner),
        bank_state=bank.state() if bank is not None else None,
        torch_threads=study.torch_threads,
    )
    path = ctx.run_dir / f"metrics_{name}.jsonl"
    sampler = build(recipe.with_token()).sampler  # the one plan_indices plans with, here
    before = candidate_usage(sampler)  # a sampler built earlier has counted problems already
    # An outcome-aware weighting merges its evidence as `experiment=offline` does.
    competence = outcome_weighting(sampler)
    ledger = competence.new_ledger() if competence is not None else None
    with MetricsWriter(path, {**ctx.identity, "sampler": name}) as out:
        outcomes = plan_indices(
            recipe,
            ctx.seed,
            EVAL_STREAM,
            range(int(study.offline.num_eval_problems)),
            on_outcome=(lambda outcome: out.write(outcome.record)) if write else None,
            ledger=ledger,
        )
    records = [o.record for o in outcomes]
    stats = summarize(records, sum(r["timings"]["total_s"] for r in records))
    calls = sum(r["num_sampler_calls"] for r in records)
    stats["us_per_draw"] = 1e6 * stats["time_breakdown_s"]["sampling"] / max(calls, 1)
    # The sampler that just planned (in this process; plan_indices tokens the recipe alike):
    # its cache's counts over these problems.
    usage = candidate_usage(build(recipe.with_token()).sampler, since=before)
    if usage is not None:
        stats["candidate_cache"] = {
            **usage,
            "us_per_draw_in_reverse_passes": 1e6 * usage["refill_s"] / max(calls, 1),
        }
    return stats


def offline_view(cfg: DictConfig, bench: dict[str, Any]) -> DictConfig:
    """The run's config with an `offline` section sized for the side-by-side run."""
    section = {
        "num_train_problems": int(bench["side_by_side_train_problems"]),
        "max_train_attempts": 10 * int(bench["side_by_side_train_problems"]),
        "num_eval_problems": int(bench["side_by_side_eval_problems"]),
        "eval_samplers": ["uniform", "mixture"],
    }
    return OmegaConf.merge(cfg, {"offline": section})

"""`household`: the candidate cache at the household budgets (B = 1,000, M = 10; issue 33).

A small bank of one household family (`benchmark.household_family`, K =
`benchmark.household_train_problems` problems solved by the hand-crafted sampler) is trained
here as `experiment=offline` trains one (its `train_banks`); then the hand-crafted sampler
and the mixture, at the bank's candidate batch (`model.candidate_batch_size`) and at
`sampler.candidate_batch_size=auto` (M x the candidates a call takes), plan the same
evaluation problems, interleaved `benchmark.household_repeats` times. A step asks one state
at most M times, so a batch of 25 leaves candidates unused; the section reports how many
each batch size drew and used (`samplers/usage.py`) and what auto does to the planning time.
Another batch size draws other candidates (the same distribution, other seeds), so the
default and auto need not take the same samples: both counts are reported as they come.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
from omegaconf import DictConfig, OmegaConf

from tamp_ll.experiments.benchmark.base import settings
from tamp_ll.experiments.benchmark.side_by_side import plan_side
from tamp_ll.experiments.common import (
    ConfigError,
    RunContext,
    build_domain,
    build_sampler,
    container,
    load_option,
    positive_int,
)

HOUSEHOLD_SIZES = (
    "household_train_problems",
    "household_eval_problems",
    "household_repeats",
)
HOUSEHOLD_BANK_DIR = "household"  # the bank is saved in <run dir>/household/bank.pt
# The samplers, in their order of planning: the mixture at the bank's candidate batch (null)
# and at auto (sampler.candidate_batch_size).
HOUSEHOLD_RUNS = ("handcrafted", "mixture", "mixture_auto")


def validate_household(cfg: DictConfig) -> None:
    """The household section's sizes and family (one-line ConfigErrors)."""
    from tamp_ll.domains.registry import HOUSEHOLD_FAMILIES

    for key in HOUSEHOLD_SIZES:
        positive_int(cfg, f"benchmark.{key}")
    family = cfg.benchmark.household_family
    if family not in HOUSEHOLD_FAMILIES:
        raise ConfigError(
            f"benchmark.household_family must be one of {', '.join(HOUSEHOLD_FAMILIES)}, "
            f"got {family!r}"
        )


def household_view(cfg: DictConfig, bench: dict[str, Any]) -> DictConfig:
    """The run's config on the household family: its domain node, the household planner
    budgets (conf/planner/household.yaml) and an `offline` section sized for the section."""
    family = str(bench["household_family"])
    view = OmegaConf.merge(
        cfg,
        {
            "offline": {
                "num_train_problems": int(bench["household_train_problems"]),
                "max_train_attempts": 10 * int(bench["household_train_problems"]),
                "num_eval_problems": int(bench["household_eval_problems"]),
                "eval_samplers": ["handcrafted", "mixture"],
            }
        },
    )
    assert isinstance(view, DictConfig)  # a merge of two DictConfigs
    # Replaced, not merged: the books domain's keys and the run's planner overrides stay out.
    view.domain = load_option("domain", f"household/{family}")
    view.planner = load_option("planner", "household")
    return view


def household(cfg: DictConfig, ctx: RunContext) -> dict[str, Any]:
    """A small household bank, then the hand-crafted sampler and the mixture at the default
    and the auto candidate batch on the same evaluation problems."""
    from tamp_ll.experiments import offline

    bench = settings(cfg)
    study = household_view(cfg, bench)
    domain = build_domain(study)
    members = offline.members_of(study, domain)
    handcrafted = container(offline.sampler_node("handcrafted"))
    mixture = container(offline.sampler_node("mixture"))
    nodes = {
        "handcrafted": handcrafted,
        "mixture": {**mixture, "candidate_batch_size": None},
        "mixture_auto": {**mixture, "candidate_batch_size": "auto"},
    }
    samplers = {name: build_sampler(nodes[name], domain) for name in ("handcrafted", "mixture")}
    summary: dict[str, Any] = {}
    t0 = time.perf_counter()
    banks = offline.train_banks(
        study,
        members,
        samplers,
        ctx.seed,
        ctx.run_dir / HOUSEHOLD_BANK_DIR,
        summary,
        collect_sampler=handcrafted,
    )
    train_s = time.perf_counter() - t0
    bank = banks[members[0][0]]
    results: dict[str, dict[str, Any]] = {}
    times: dict[str, list[float]] = {name: [] for name in HOUSEHOLD_RUNS}
    # Interleaved, so a slow minute of a shared machine hits every sampler alike; the counts
    # are the first repeat's (every repeat plans the same problems with the same seeds).
    for repeat in range(int(bench["household_repeats"])):
        for name in HOUSEHOLD_RUNS:
            stats = plan_side(
                study,
                ctx,
                f"household_{name}",
                nodes[name],
                bank if name != "handcrafted" else None,
                write=repeat == 0,
            )
            times[name].append(stats["mean_time_per_problem_s"])
            results.setdefault(name, stats)
    for name, stats in results.items():
        stats["time_per_problem_s_repeats"] = times[name]
        stats["median_time_per_problem_s"] = float(np.median(times[name]))
    default, auto = results["mixture"], results["mixture_auto"]
    return {
        "family": str(bench["household_family"]),
        "planner": container(study.planner),
        "train_problems": int(bench["household_train_problems"]),
        "eval_problems": int(bench["household_eval_problems"]),
        "repeats": int(bench["household_repeats"]),
        "bank_candidate_batch_size": int(bank.config.candidate_batch_size),
        "train": summary.get("train", {}),
        "train_s": train_s,
        "samplers": results,
        "time_ratio_auto_over_default": auto["median_time_per_problem_s"]
        / default["median_time_per_problem_s"],
        "used_share_default": default["candidate_cache"]["used_share"],
        "used_share_auto": auto["candidate_cache"]["used_share"],
    }

"""`experiment=offline`: learn samplers from K uniform-solved problems, compare on fresh ones.

Training problems and evaluation problems come from different seeded streams, and every
evaluated sampler sees exactly the same evaluation problems.
"""

from __future__ import annotations

import logging
import time
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf
from tqdm import tqdm

from tamp_ll.core.interfaces import Domain
from tamp_ll.core.io import write_json_atomic
from tamp_ll.experiments.aux_norm import aux_norm_settings
from tamp_ll.experiments.common import (
    ConfigError,
    MetricsWriter,
    build_domain,
    build_logger,
    build_planner_config,
    build_trainer_settings,
    plan_problems,
    positive_int,
    problem_rngs,
    seed_everything,
    summarize,
)
from tamp_ll.learning.aux_norm import load_or_estimate
from tamp_ll.learning.dataset import TransitionDataset, TransitionStore
from tamp_ll.learning.records import records_from_result
from tamp_ll.planning.sesame import SeSamEPlanner
from tamp_ll.samplers.bank import GENERIC, MODES, NSRT, SPECIALIZED, BankSampler, SamplerBank
from tamp_ll.samplers.uniform import UniformSampler

log = logging.getLogger(__name__)
TRAIN_STREAM, EVAL_STREAM = 1, 2
CHUNK_PROBLEMS = 25  # demonstrations per dataset chunk file


def collect_demonstrations(
    domain: Domain,
    planner: SeSamEPlanner,
    seed: int,
    num_solved: int,
    max_attempts: int,
    store: TransitionStore | None = None,
    include_failures: bool = True,
    progress: bool = True,
) -> tuple[TransitionDataset, dict[str, int]]:
    """Plan with the uniform sampler until `num_solved` problems are solved; keep their records.

    Success records come from the solved plans; the failed samples of every attempted
    problem are kept too (the NSRT classifier's negatives).
    """
    dataset, pending = TransitionDataset(), TransitionDataset()
    solved = attempted = 0
    bar = tqdm(total=num_solved, desc=f"collect {domain.name}", disable=not progress)
    sampler = UniformSampler()
    while solved < num_solved and attempted < max_attempts:
        task_rng, plan_rng = problem_rngs(seed, attempted, TRAIN_STREAM)
        task = domain.sample_task(task_rng)
        result = planner.solve(task, sampler, plan_rng)
        attempted += 1
        pending.add(records_from_result(domain, task, result, include_failures))
        if result.solved:
            solved += 1
            bar.update(1)
        if store is not None and (attempted % CHUNK_PROBLEMS == 0 or solved == num_solved):
            store.append(pending)
            dataset.extend(pending)
            pending = TransitionDataset()
    bar.close()
    if len(pending):
        if store is not None:
            store.append(pending)
        dataset.extend(pending)
    return dataset, {"num_solved": solved, "num_attempted": attempted}


def run(cfg: DictConfig, run_dir: Path) -> dict[str, Any]:
    """Collect, fit the bank, evaluate every sampler in `offline.eval_samplers`."""
    off = cfg.offline
    seed = int(cfg.seed)
    num_train = positive_int(cfg, "offline.num_train_problems")
    num_eval = positive_int(cfg, "offline.num_eval_problems")
    max_attempts = positive_int(cfg, "offline.max_train_attempts")
    samplers = list(off.eval_samplers)
    unknown = [s for s in samplers if s not in MODES]
    if unknown:
        raise ConfigError(
            f"unknown offline.eval_samplers {unknown} (choose from: {', '.join(MODES)})"
        )
    planner_config = build_planner_config(cfg)
    trainer = build_trainer_settings(cfg)
    domain = build_domain(cfg)
    seed_everything(seed, cfg.torch_threads)
    planner = SeSamEPlanner(domain, planner_config)
    logger = build_logger(cfg, run_dir)
    start = time.perf_counter()
    summary: dict[str, Any] = {
        "experiment": "offline",
        "domain": domain.name,
        "seed": seed,
        "planner": planner_config.__dict__,
    }
    try:
        if off.bank_checkpoint:
            bank = SamplerBank.load(off.bank_checkpoint, trainer)
            summary["bank_checkpoint"] = str(off.bank_checkpoint)
        else:
            bank = _train_bank(
                cfg,
                domain,
                planner,
                seed,
                num_train,
                max_attempts,
                samplers,
                trainer,
                run_dir,
                summary,
            )
        summary["samplers"] = {}
        for mode in samplers:
            sampler = BankSampler(domain, mode, bank=bank)
            writer = MetricsWriter(run_dir / f"metrics_{mode}.jsonl")
            try:
                records, _ = plan_problems(
                    planner,
                    domain,
                    sampler,
                    seed,
                    range(num_eval),
                    EVAL_STREAM,
                    writer,
                    desc=f"eval {mode}",
                    progress=bool(cfg.progress),
                )
            finally:
                writer.close()
            summary["samplers"][mode] = summarize(
                records, sum(r["timings"]["total_s"] for r in records)
            )
            logger.log(
                {"sampler": mode, **summary["samplers"][mode]}, step=len(summary["samplers"])
            )
        summary["wall_time_s"] = time.perf_counter() - start
        table = results_table(summary["samplers"])
        (run_dir / "results.md").write_text(table + "\n")
        from tamp_ll.analysis.plots import plot_sampler_comparison

        plot_sampler_comparison(
            summary["samplers"],
            run_dir / "samplers.png",
            title=f"{domain.name}: K={num_train} training problems",
        )
        write_json_atomic(run_dir / "summary.json", summary)
        logger.log_summary(summary)
    finally:
        logger.finish()
    log.info("offline results on %s:\n%s", domain.name, table)
    return summary


def _train_bank(
    cfg: DictConfig,
    domain: Domain,
    planner: SeSamEPlanner,
    seed: int,
    num_train: int,
    max_attempts: int,
    samplers: list[str],
    trainer: Any,
    run_dir: Path,
    summary: dict[str, Any],
) -> SamplerBank:
    t0 = time.perf_counter()
    dataset, stats = collect_demonstrations(
        domain,
        planner,
        seed,
        num_train,
        max_attempts,
        TransitionStore(run_dir / "dataset"),
        bool(cfg.offline.include_failures),
        bool(cfg.progress),
    )
    if stats["num_solved"] == 0:
        raise ConfigError(
            f"the uniform sampler solved none of {stats['num_attempted']} training problems"
        )
    collect_s = time.perf_counter() - t0
    norms, norm_path, cached = load_or_estimate(
        domain, seed, cfg.aux_norm.cache_dir, aux_norm_settings(cfg)
    )
    kinds = [SPECIALIZED, GENERIC] + ([NSRT] if NSRT in samplers else [])
    bank = SamplerBank(
        OmegaConf.to_container(cfg.model, resolve=True),
        OmegaConf.to_container(cfg.nsrt, resolve=True),
        {k: v.tolist() for k, v in norms.items()},
        trainer,
        seed,
        meta={"domain": domain.name, "num_train_problems": num_train, **stats},
    )
    t1 = time.perf_counter()
    controllers = {c.name: c for c in domain.controllers}
    fitted = bank.fit(dataset, controllers, kinds)
    fit_s = time.perf_counter() - t1
    bank.save(run_dir / "bank.pt")
    summary["train"] = {
        **stats,
        "records": dataset.counts(),
        "models": fitted,
        "collect_s": collect_s,
        "fit_s": fit_s,
        "aux_norm": {k: v.tolist() for k, v in norms.items()},
        "aux_norm_cache": {"path": str(norm_path), "hit": cached},
    }
    log.info(
        "collected %s in %.0f s; fitted %d models in %.0f s", stats, collect_s, len(fitted), fit_s
    )
    return bank


def results_table(per_sampler: dict[str, dict[str, Any]]) -> str:
    """Markdown table: solve rate and samples per solved problem per sampler."""
    lines = [
        "| sampler | solved | solve rate | mean samples / solved | median | time / problem (s) |",
        "|---|---|---|---|---|---|",
    ]

    def count(value: float | None) -> str:
        return "-" if value is None else f"{value:,.0f}"

    for mode, s in per_sampler.items():
        lines.append(
            f"| {mode} | {s['num_solved']}/{s['num_problems']} | {s['solve_rate']:.1%} | "
            f"{count(s['mean_samples_per_solved'])} | {count(s['median_samples_per_solved'])} | "
            f"{s['mean_time_per_problem_s']:.2f} |"
        )
    return "\n".join(lines)

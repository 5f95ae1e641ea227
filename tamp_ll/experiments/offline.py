"""`experiment=offline`: learn samplers from K solved problems, compare them on fresh ones.

Per domain (each member of a suite), the uniform sampler plans a seeded training stream until
K problems are solved (`offline.num_train_problems`; cached and nested in K); the bank is
fitted on the plans' steps; then every sampler in `offline.eval_samplers` plans the same
fresh problems of each domain. Methods with `training_scope: domain` use models fitted on
that domain's data alone; `training_scope: all` (the cross-domain samplers) use generic
models fitted on every domain's data pooled. A sampler that learns from the planner's
outcomes (the competence weighting) starts every domain's evaluation from an empty posterior
and merges its evidence in fixed chunks of problems in index order, so `offline.workers`
does not change the results.
"""

from __future__ import annotations

import hashlib
import json
import logging
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from omegaconf import DictConfig

from tamp_ll.analysis.methods import features_label
from tamp_ll.core.interfaces import Domain
from tamp_ll.core.io import outputs_line, write_json_atomic
from tamp_ll.core.keys import controller_key
from tamp_ll.core.seeding import seed_everything
from tamp_ll.experiments.common import (
    ConfigError,
    MetricsWriter,
    RunContext,
    RunInterrupted,
    build_aux_norm_settings,
    build_domain,
    build_logger,
    build_model_config,
    build_nsrt_config,
    build_planner_config,
    build_sampler,
    build_trainer_settings,
    check_task_generation,
    container,
    load_option,
    positive_int,
    summarize,
)
from tamp_ll.experiments.loggers import RunLogger
from tamp_ll.experiments.parallel import PlanRecipe, plan_indices
from tamp_ll.experiments.parallel import build as build_recipe
from tamp_ll.learning.aux_norm import config_key, load_or_estimate
from tamp_ll.learning.dataset import TransitionDataset
from tamp_ll.learning.demonstrations import (
    DemonstrationCache,
    DemonstrationStats,
    PlanProblems,
    planned,
)
from tamp_ll.learning.stream_data import (
    StreamDataError,
    stream_problems,
    stream_run,
    stream_training_data,
)
from tamp_ll.learning.updates import apply_updates, fit_jobs, prepare_updates
from tamp_ll.models.bank import CheckpointError, ModelBank, ModelSpec
from tamp_ll.models.sampling import apply_sampling_settings
from tamp_ll.samplers.base import LearnedSampler, required_models
from tamp_ll.samplers.competence import outcome_weighting
from tamp_ll.samplers.weighting import ReferenceData

log = logging.getLogger(__name__)
TRAIN_STREAM, EVAL_STREAM = 1, 2
CROSS_DOMAIN = "cross_domain"  # the bank of generic models fitted on every domain's data
UNIFORM_SAMPLER = {"_target_": "tamp_ll.samplers.uniform.UniformSampler"}
# The closing line's files: the bank (banks/ for a suite) is what sampler.checkpoint takes.
OUTPUTS = (
    "bank.pt", "banks", "results.md", "samplers.png", "summary.json", "metrics_*.jsonl",
    "metrics.csv",
)  # fmt: skip


# ----- what is evaluated ------------------------------------------------------------------
def sampler_node(entry: str) -> DictConfig:
    """The config of an `eval_samplers` entry: `<sampler>` or `<sampler>@<weighting>`."""
    name, _, weighting = entry.partition("@")
    extra = [f"sampler/weighting={weighting}"] if weighting else []
    return load_option("sampler", name, extra)


def members_of(cfg: DictConfig, domain: Domain) -> list[tuple[str, dict[str, Any]]]:
    """(name, resolved config) of each domain the study covers: a suite's members, or itself."""
    members = getattr(domain, "members", None)
    if members:
        return [(name, container(cfg.domain.members[name])) for name in members]
    return [(domain.name, container(cfg.domain))]


def eval_entries(cfg: DictConfig) -> list[str]:
    """The evaluated samplers, checked: a non-empty list without repeats."""
    entries = [str(e) for e in cfg.offline.eval_samplers]
    if not entries:
        raise ConfigError("offline.eval_samplers is empty")
    repeated = sorted({e for e in entries if entries.count(e) > 1})
    if repeated:
        raise ConfigError(f"offline.eval_samplers lists {', '.join(repeated)} twice")
    return entries


def validate(cfg: DictConfig) -> None:
    """Sizes, samplers, checkpoint and domain, before anything is collected."""
    off = cfg.offline
    num_train = positive_int(cfg, "offline.num_train_problems")
    positive_int(cfg, "offline.num_eval_problems")
    max_attempts = positive_int(cfg, "offline.max_train_attempts")
    positive_int(cfg, "offline.workers")
    if off.max_other_records is not None:
        positive_int(cfg, "offline.max_other_records", minimum=0)
    if max_attempts < num_train:
        raise ConfigError(
            f"offline.max_train_attempts ({max_attempts}) is below "
            f"offline.num_train_problems ({num_train})"
        )
    domain = build_domain(cfg)
    check_task_generation(domain)
    for entry in eval_entries(cfg):
        build_sampler(sampler_node(entry), domain)
    if off.get("train_from"):
        check_train_from(cfg, domain)
    if off.bank_checkpoint:
        members = members_of(cfg, domain)
        banks = load_banks(Path(str(off.bank_checkpoint)), members, container(cfg.model))
        for name, node in members:  # feature group, controllers, boxes: before any write
            try:
                banks[name].check_compatible(build_domain(node))
            except CheckpointError as exc:
                raise ConfigError(f"bad offline.bank_checkpoint: {exc}") from exc


def check_train_from(cfg: DictConfig, domain: Domain) -> None:
    """`offline.train_from`: a finished lifelong run with its store, under this run's feature
    group, that planned every domain of the study (ConfigError naming what is wrong)."""
    off = cfg.offline
    if off.bank_checkpoint:
        raise ConfigError("offline.train_from and offline.bank_checkpoint exclude each other")
    run_dir = Path(str(off.train_from))
    try:
        record = stream_run(run_dir)
        planned = {p["domain"] for p in stream_problems(run_dir)}
    except StreamDataError as exc:
        raise ConfigError(f"bad offline.train_from: {exc}") from exc
    if (record["config"].get("lifelong") or {}).get("model_scope", "shared") != "shared":
        raise ConfigError(
            f"bad offline.train_from: {run_dir} ran with lifelong.model_scope=domain, so its "
            "records carry per-domain model keys the offline study's samplers do not read"
        )
    theirs = features_label(record["config"].get("features"))
    ours = features_label(container(cfg.features) if cfg.get("features") else None)
    if theirs != ours:
        raise ConfigError(
            f"bad offline.train_from: {run_dir} ran under features={theirs}, this run under "
            f"features={ours} (its records' features would not match the samplers')"
        )
    missing = [name for name, _ in members_of(cfg, domain) if name not in planned]
    if missing:
        raise ConfigError(f"bad offline.train_from: {run_dir} planned no {', '.join(missing)}")


# ----- banks --------------------------------------------------------------------------------
def bank_paths(run_dir: Path, members: list[tuple[str, Any]]) -> dict[str, Path]:
    """Where the banks of a run live: bank.pt for one domain; banks/<member>.pt for a suite."""
    if len(members) == 1:
        return {members[0][0]: run_dir / "bank.pt", CROSS_DOMAIN: run_dir / "bank.pt"}
    paths = {name: run_dir / "banks" / f"{name}.pt" for name, _ in members}
    paths[CROSS_DOMAIN] = run_dir / "banks" / f"{CROSS_DOMAIN}.pt"
    return paths


def load_banks(
    path: Path, members: list[tuple[str, Any]], model_config: dict[str, Any]
) -> dict[str, ModelBank]:
    """Banks from `offline.bank_checkpoint`: one bank.pt, or a run's directory of banks.

    They sample with this run's `model` sampling settings (k, eta, backend, batch size), not
    the ones stored with them, so one bank can be evaluated at several k.
    """
    try:
        if path.is_file():
            bank = ModelBank.load(path)
            banks = {name: bank for name in [*(m for m, _ in members), CROSS_DOMAIN]}
        elif path.is_dir():
            banks = {name: ModelBank.load(file) for name, file in bank_paths(path, members).items()}
        else:
            raise CheckpointError(f"bank checkpoint not found: {path}")
    except CheckpointError as exc:
        raise ConfigError(f"bad offline.bank_checkpoint: {exc}") from exc
    try:
        for bank in {id(b): b for b in banks.values()}.values():
            apply_sampling_settings(bank, model_config)
    except ValueError as exc:
        raise ConfigError(f"bad model sampling settings: {exc}") from exc
    return banks


def _specs(samplers: dict[str, Any], scope: str) -> list[ModelSpec]:
    specs: list[ModelSpec] = []
    for sampler in samplers.values():
        if isinstance(sampler, LearnedSampler) and sampler.training_scope == scope:
            specs += [s for s in required_models(sampler) if s not in specs]
    return specs


def collect(
    cfg: DictConfig,
    name: str,
    node: dict[str, Any],
    seed: int,
    collect_sampler: dict[str, Any] | None = None,
) -> tuple[TransitionDataset, dict[str, int]]:
    """The uniform sampler's records on one domain's training stream, until K are solved.

    `collect_sampler` plans them instead (a sampler node: the benchmark's household section
    collects with the hand-crafted sampler; its cache entries are apart from uniform's).
    Planned in batches over `offline.workers` processes; the data (and the cache's chunks
    and manifest) are the same for any worker count (learning/demonstrations.py).
    """
    off = cfg.offline
    workers = int(off.workers)
    sampler = UNIFORM_SAMPLER if collect_sampler is None else collect_sampler
    recipe = PlanRecipe(
        domain=node,
        sampler=sampler,
        planner=container(cfg.planner),
        record_transitions=True,
        include_failures=bool(off.include_failures),
        max_other_records=off.max_other_records,
        torch_threads=cfg.torch_threads,
    ).with_token()
    built = build_recipe(recipe)

    def plan(indices: Sequence[int]) -> list[tuple[bool, list]]:
        outcomes = plan_indices(recipe, seed, TRAIN_STREAM, indices, workers=workers)
        return [(bool(o.record["solved"]), o.transitions) for o in outcomes]

    meta = {
        "domain": config_key(built.domain, node),
        "planner": container(cfg.planner),
        "include_failures": bool(off.include_failures),
        "max_other_records": off.max_other_records,
        "seed": seed,
        # Only another collector is named, so the uniform caches keep their keys.
        **({"sampler": sampler} if sampler != UNIFORM_SAMPLER else {}),
    }
    digest = hashlib.sha256(json.dumps(meta, sort_keys=True).encode()).hexdigest()[:10]
    folder = Path(str(cfg.aux_norm.cache_dir)) / "demonstrations" / f"{meta['domain']}-{digest}"
    num_train, max_attempts = int(off.num_train_problems), int(off.max_train_attempts)
    if off.cache_demonstrations:
        cache = DemonstrationCache(folder, meta)
        data, stats = cache.collect(plan, num_train, max_attempts, workers)
    else:
        data, stats = _collect_uncached(plan, num_train, max_attempts, workers)
    if stats.num_solved < num_train:
        raise ConfigError(
            f"the {'uniform' if collect_sampler is None else 'collecting'} sampler solved "
            f"{stats.num_solved} of {stats.num_attempted} {name} "
            f"training problems, fewer than offline.num_train_problems={num_train}; raise "
            "offline.max_train_attempts"
        )
    return data, {
        "num_solved": stats.num_solved,
        "num_attempted": stats.num_attempted,
        "from_cache": stats.from_cache,
    }


def _collect_uncached(
    plan: PlanProblems, num_solved: int, max_attempts: int, workers: int = 1
) -> tuple[TransitionDataset, DemonstrationStats]:
    """`DemonstrationCache.collect` without the cache: batches need not end at chunks."""
    data, solved, attempted = TransitionDataset(), 0, 0
    for index, ok, records in planned(plan, 0, num_solved, max_attempts, workers):
        data.add(records)
        solved += ok
        attempted = index + 1
    return data, DemonstrationStats(solved, attempted, 0)


def train_banks(
    cfg: DictConfig,
    members: list[tuple[str, dict[str, Any]]],
    samplers: dict[str, Any],
    seed: int,
    run_dir: Path,
    summary: dict[str, Any],
    logger: RunLogger | None = None,
    collect_sampler: dict[str, Any] | None = None,
) -> dict[str, ModelBank]:
    """Collect each domain's data, then fit the banks its samplers need (then save them).

    The data are the uniform sampler's, or `collect_sampler`'s (a sampler node; `collect`).

    Every fit of the study (each domain's, and a suite's cross-domain generic models) runs in
    one pool of `offline.workers` processes, longest first, so no worker idles at the end of
    one domain's fits while another domain's wait; fits are seeded, so the models are those
    of fitting each bank by itself, bit for bit. Each fit's loss curves go to `logger` as
    `fit/<bank>/<kind:key>/<curve>`; the summary keeps their first and final epochs.
    """
    trainer = build_trainer_settings(cfg)
    aux_settings = build_aux_norm_settings(cfg)
    model_cfg, nsrt_cfg = container(cfg.model), container(cfg.nsrt)
    domain_specs, all_specs = _specs(samplers, "domain"), _specs(samplers, "all")
    # Typed models are the same whichever scope asks for them: fit them once, per domain.
    per_domain = domain_specs + [s for s in all_specs if s.pooling == "specialized"]
    per_domain = list(dict.fromkeys(per_domain))
    single = len(members) == 1
    if single:
        per_domain = list(dict.fromkeys(per_domain + all_specs))
    banks: dict[str, ModelBank] = {}
    jobs: dict[str, list[Any]] = {}
    pooled = TransitionDataset()
    controllers_all: dict[str, Any] = {}
    train_info: dict[str, Any] = {}
    for name, node in members:
        domain = build_domain(node)
        t0 = time.perf_counter()
        if cfg.offline.get("train_from"):
            data, stats = stream_training_data(Path(str(cfg.offline.train_from)), name)
        else:
            data, stats = collect(cfg, name, node, seed, collect_sampler)
        collect_s = time.perf_counter() - t0
        pooled.extend(data)
        controllers = {controller_key(domain, c): c for c in domain.controllers}
        controllers_all.update(controllers)
        norms, norm_path, hit = load_or_estimate(
            domain, seed, cfg.aux_norm.cache_dir, aux_settings, config_key(domain, node)
        )
        banks[name] = ModelBank(
            model_cfg,
            nsrt_cfg,
            {k: v.tolist() for k, v in norms.items()},
            seed,
            meta={
                "domain": name,
                "num_train_problems": int(cfg.offline.num_train_problems),
                **stats,
            },
        )
        jobs[name] = prepare_updates(
            banks[name], data, None, per_domain, controllers, positives="success"
        )
        train_info[name] = {
            **stats,
            "records": data.counts(),
            "collect_s": collect_s,
            "aux_norm_cache": {"path": str(norm_path), "hit": hit},
        }
        log.info("%s: collected %s in %.0f s", name, stats, collect_s)
    if not single:
        banks[CROSS_DOMAIN] = _cross_domain_bank(cfg, seed)
        generic = [s for s in all_specs if s.pooling == "generic"]
        jobs[CROSS_DOMAIN] = prepare_updates(
            banks[CROSS_DOMAIN], pooled, None, generic, controllers_all, positives="success"
        )
    t1 = time.perf_counter()
    every_job = [job for name in jobs for job in jobs[name]]
    fitted = iter(fit_jobs(every_job, trainer, int(cfg.offline.workers)))
    curves: list[tuple[str, dict[str, list[float]]]] = []  # every fit, side by side
    for name, bank_jobs in jobs.items():
        updates = apply_updates(banks[name], bank_jobs, [next(fitted) for _ in bank_jobs])
        train_info.setdefault(name, {}).update(
            models={u.model: u.new_records for u in updates},
            fit_s=sum(u.seconds for u in updates),  # its fits' own seconds (the pool shares)
            losses={u.model: u.losses() for u in updates},
        )
        curves += [(f"{name}/{u.model}", u.curves) for u in updates]
        log.info(
            "%s: fitted %d models (%.0f s of fits)", name, len(updates), train_info[name]["fit_s"]
        )
    summary["fit_wall_s"] = time.perf_counter() - t1
    if logger is not None:
        logger.log_fits(curves)
    if single:
        banks[CROSS_DOMAIN] = banks[members[0][0]]
    else:
        _borrow_typed_models(banks, members, all_specs)
    paths = bank_paths(run_dir, members)
    for name, bank in banks.items():
        if name == CROSS_DOMAIN and single:
            continue
        bank.save(paths[name])
    summary["train"] = train_info
    return banks


def _cross_domain_bank(cfg: DictConfig, seed: int) -> ModelBank:
    """The empty bank of a suite's generic models on every domain's data."""
    suite = build_domain(cfg)
    norms, _, _ = load_or_estimate(
        suite,
        seed,
        cfg.aux_norm.cache_dir,
        build_aux_norm_settings(cfg),
        config_key(suite, container(cfg.domain)),
    )
    return ModelBank(
        container(cfg.model),
        container(cfg.nsrt),
        {k: v.tolist() for k, v in norms.items()},
        seed,
        meta={"domain": CROSS_DOMAIN, "num_train_problems": int(cfg.offline.num_train_problems)},
    )


def _borrow_typed_models(
    banks: dict[str, ModelBank], members: list[tuple[str, Any]], all_specs: list[ModelSpec]
) -> None:
    """The cross-domain bank serves each domain's typed models (fitted per domain)."""
    bank = banks[CROSS_DOMAIN]
    typed = {s.kind for s in all_specs if s.pooling == "specialized"}
    for name, _ in members:
        for kind, key, model in banks[name].models():
            if kind in typed:
                bank.put(kind, key, model)
        for key, schema in banks[name].schemas.items():
            for domain in banks[name].domains:
                bank.register(domain, key, schema)


# ----- evaluation ---------------------------------------------------------------------------
def run(cfg: DictConfig, ctx: RunContext) -> dict[str, Any]:
    """Collect, fit the banks, evaluate every sampler in `offline.eval_samplers`."""
    off = cfg.offline
    seed = ctx.seed
    seed_everything(seed, cfg.torch_threads)
    build_model_config(cfg)
    build_nsrt_config(cfg)
    planner_config = build_planner_config(cfg)
    domain = build_domain(cfg)
    members = members_of(cfg, domain)
    entries = eval_entries(cfg)
    nodes = {entry: container(sampler_node(entry)) for entry in entries}
    samplers = {entry: build_sampler(nodes[entry], domain) for entry in entries}
    # Weightings fitted on another run (proportional, classifier) get that run evaluated first.
    references = reference_entries(entries, samplers)
    for entry in references.values():
        if entry not in samplers:
            nodes[entry] = container(sampler_node(entry))
            samplers[entry] = build_sampler(nodes[entry], domain)
    logger = build_logger(cfg, ctx.run_dir)
    start = time.perf_counter()
    summary: dict[str, Any] = {
        "experiment": "offline",
        "domain": domain.name,
        "domains": [m for m, _ in members],
        "planner": planner_config.__dict__,
        "num_train_problems": int(off.num_train_problems),
        **({"train_from": str(off.train_from)} if off.get("train_from") else {}),
        "samplers": {},
        **ctx.identity,
    }
    phase = "collecting and fitting"
    status = "success"
    try:
        if off.bank_checkpoint:
            banks = load_banks(Path(str(off.bank_checkpoint)), members, container(cfg.model))
            summary["bank_checkpoint"] = str(off.bank_checkpoint)
            # A lifelong run's bank records no K: the configured one labels the results.
            meta_k = banks[members[0][0]].meta.get("num_train_problems")
            summary["num_train_problems"] = int(meta_k or off.num_train_problems)
        else:
            banks = train_banks(cfg, members, samplers, seed, ctx.run_dir, summary, logger)
        phase = "evaluating"
        recorded: dict[str, ReferenceData] = {}
        for step, entry in enumerate(evaluation_order(entries, references)):
            sampler, weighting_state = samplers[entry], None
            reference = references.get(entry)
            if reference is not None:
                sampler.weighting.fit_reference(recorded[reference])
                weighting_state = sampler.weighting.state()
            result, data = evaluate(
                cfg, ctx, entry, nodes[entry], sampler, members, banks,
                record_sources=entry in references.values(), weighting_state=weighting_state,
            )  # fmt: skip
            summary["samplers"][entry] = result
            if data is not None:
                recorded[entry] = data
            logger.log({"sampler_index": step, **result}, step=step)
        phase = "writing the results"
        summary["wall_time_s"] = time.perf_counter() - start
        table = results_table(summary["samplers"], per_domain=len(members) > 1)
        (ctx.run_dir / "results.md").write_text(table + "\n")
        from tamp_ll.analysis.plots import plot_sampler_comparison

        plot_sampler_comparison(
            summary["samplers"],
            ctx.run_dir / "samplers.png",
            title=f"{domain.name}: K={summary['num_train_problems']} training problems per domain",
        )
        write_json_atomic(ctx.run_dir / "summary.json", summary)
        logger.log_figure("figures/samplers", ctx.run_dir / "samplers.png")
        log.info("offline results on %s:\n%s", domain.name, table)
    except KeyboardInterrupt as exc:
        status = "interrupted"
        summary.update(interrupted=True, wall_time_s=time.perf_counter() - start)
        write_json_atomic(ctx.run_dir / "summary.json", summary)
        done = len(summary["samplers"])
        raise RunInterrupted(
            f"interrupted while {phase} ({done} of {len(entries)} samplers evaluated); "
            f"partial results in {ctx.run_dir}"
        ) from exc
    finally:
        logger.finish(status)
    log.info("%s", outputs_line(ctx.run_dir, OUTPUTS))
    return summary


def reference_entries(entries: list[str], samplers: dict[str, Any]) -> dict[str, str]:
    """entry -> the entry whose run its weighting is fitted on (proportional, classifier)."""
    out = {}
    for entry in entries:
        weighting = getattr(samplers[entry], "weighting", None)
        if weighting is not None and weighting.needs_reference:
            out[entry] = weighting.reference or f"{entry.partition('@')[0]}@uniform"
            if out[entry] == entry:
                raise ConfigError(f"{entry}: a weighting cannot be fitted on its own run")
    return out


def evaluation_order(entries: list[str], references: dict[str, str]) -> list[str]:
    """The entries with every reference run first (added when not listed)."""
    first = [r for r in dict.fromkeys(references.values())]
    return first + [e for e in entries if e not in first]


def evaluate(
    cfg: DictConfig,
    ctx: RunContext,
    entry: str,
    node: dict[str, Any],
    sampler: Any,
    members: list[tuple[str, dict[str, Any]]],
    banks: dict[str, ModelBank],
    record_sources: bool = False,
    weighting_state: dict[str, Any] | None = None,
) -> tuple[dict[str, Any], ReferenceData | None]:
    """Plan every domain's evaluation problems with one sampler; metrics_<entry>.jsonl."""
    learned = isinstance(sampler, LearnedSampler)
    per_domain: dict[str, Any] = {}
    everything: list[dict[str, Any]] = []
    data = ReferenceData() if record_sources else None
    with MetricsWriter(
        ctx.run_dir / f"metrics_{entry}.jsonl", {**ctx.identity, "sampler": entry}
    ) as writer:
        for name, member_node in members:
            bank = None
            if learned:
                bank = banks[CROSS_DOMAIN if sampler.training_scope == "all" else name]
            recipe = PlanRecipe(
                domain=member_node,
                sampler=node,
                planner=container(cfg.planner),
                bank_state=bank.state() if bank is not None else None,
                record_sources=record_sources,
                weighting_state=weighting_state,
                torch_threads=cfg.torch_threads,
            )
            records: list[dict[str, Any]] = []

            def keep(outcome: Any, records: list = records) -> None:
                records.append(outcome.record)
                writer.write(outcome.record)
                for controller, source, x, valid, in_plan in outcome.sources:
                    data.add(controller, source, x, valid, in_plan)

            competence = outcome_weighting(sampler)
            ledger = competence.new_ledger() if competence is not None else None
            plan_indices(
                recipe,
                ctx.seed,
                EVAL_STREAM,
                range(int(cfg.offline.num_eval_problems)),
                workers=int(cfg.offline.workers),
                on_outcome=keep,
                ledger=ledger,
            )
            per_domain[name] = summarize(records, sum(r["timings"]["total_s"] for r in records))
            if ledger is not None:
                per_domain[name]["competence"] = ledger.summary()
            everything += records
    result = summarize(everything, sum(r["timings"]["total_s"] for r in everything))
    result["domains"] = per_domain
    return result, data


def results_table(per_sampler: dict[str, dict[str, Any]], per_domain: bool = False) -> str:
    """Markdown: samples per attempted problem (failures charged B) and solve rate per sampler."""
    header = [
        "| sampler | solved | samples / attempted problem | mean samples / solved "
        "| median / solved | time / problem (s) |",
        "|---|---:|---:|---:|---:|---:|",
    ]

    def count(value: float | None) -> str:
        return "-" if value is None else f"{value:,.0f}"

    def row(name: str, s: dict[str, Any]) -> str:
        return (
            f"| {name} | {s['num_solved']}/{s['num_problems']} ({s['solve_rate']:.1%}) | "
            f"{count(s['mean_samples_per_attempted'])} | {count(s['mean_samples_per_solved'])} | "
            f"{count(s['median_samples_per_solved'])} | {s['mean_time_per_problem_s']:.3f} |"
        )

    lines = header + [row(name, s) for name, s in per_sampler.items()]
    if per_domain:
        lines += [
            "",
            "Per domain:",
            "",
            header[0].replace("| sampler |", "| sampler | domain |"),
            "|---|---|---:|---:|---:|---:|---:|",
        ]
        for name, s in per_sampler.items():
            for domain, d in s["domains"].items():
                lines.append(row(name, d).replace(f"| {name} |", f"| {name} | {domain} |", 1))
    return "\n".join(lines)

"""`experiment=lifelong`: a stream of problems from several domains, samplers updated every U.

The stream visits `lifelong.domains` (shuffled by the seed, or fixed), `problems_per_domain`
problems of each as one block. Problems are planned in cycles of `update_every`; each cycle
uses the samplers as they stood after the previous update, and after it every model whose
key received new positives is updated by the configured strategy (`strategy=`). Problem i's
task and planner generators come from (seed, i), so any prefix of a run is reproducible,
and the problems of a cycle may be planned, and an update's models fitted, in parallel
(`lifelong.workers`) with identical metrics and models.

After every problem and every update the run's state is saved atomically under
`workspace/` (stream position, counters, the bank with its optimizer states); the records
of every problem are in `store/`. `resume=true` continues a run killed at any point.

Every solved stream problem's plan is appended to `plans.jsonl` (experiment=verify's format,
with the problem's stream index, domain config, seed, stream and cycle) when the problem is
committed; a resume cuts it back to the committed `cumulative_solved` lines, so each plan is
written exactly once. The held-out forgetting-eval problems are not written (like their
metrics, they stay out of the stream's files). `domains.json` holds the resolved config of
every domain of the stream, so verify rebuilds the worlds the plans were made in.

With the competence weighting, the evidence of every problem is merged, in index order,
into a ledger saved with the state (`state.json`, `extra.competence`); each chunk of
problems is planned from the ledger at its start, and each update applies the weighting's
`at_update` rule to the evidence of the models it changed (samplers/competence.py).
"""

from __future__ import annotations

import json
import logging
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from omegaconf import DictConfig, OmegaConf

from tamp_ll.config.loading import ConfigError, load_option
from tamp_ll.core.keys import MODEL_SCOPE_KEY, controller_key, family_namespace
from tamp_ll.core.seeding import seed_everything
from tamp_ll.experiments.common import (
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
    instantiate,
    positive_int,
    summarize,
)
from tamp_ll.experiments.lifelong_report import (
    read_jsonl_lines,
    write_outputs,
)
from tamp_ll.experiments.lifelong_state import (
    STATE_FILE,
    StreamState,
    Workspace,
    append_jsonl,
    complete_records,
    fault_point,
    read_state,
)
from tamp_ll.experiments.parallel import PlanRecipe, ProblemOutcome, plan_indices
from tamp_ll.experiments.verify import DOMAINS_FILE, PLANS_FILE
from tamp_ll.learning.aux_norm import config_key, load_or_estimate
from tamp_ll.learning.dataset import ProblemStore, TransitionDataset
from tamp_ll.learning.strategies import UpdateStrategy
from tamp_ll.learning.updates import ModelUpdate, update_bank
from tamp_ll.models.bank import NORM_DOMAIN_SEPARATOR, ModelBank
from tamp_ll.samplers.base import LearnedSampler, required_models
from tamp_ll.samplers.competence import CompetenceWeighting, EvidenceLedger, outcome_weighting

log = logging.getLogger(__name__)
RESUMABLE = True
STREAM = 3  # the lifelong stream's problem generators: problem_rngs(seed, index, STREAM)
FORGETTING_STREAM = 1000  # + the domain's position in lifelong.domains: held-out problems
DOMAIN_ORDERS = ("shuffled", "fixed")
COMPETENCE = "competence"  # StreamState.extra entry: the evidence ledger's state


# ----- the stream -------------------------------------------------------------------------
@dataclass(frozen=True)
class Stream:
    """Which domain each stream index belongs to, and where the cycles end."""

    names: tuple[str, ...]  # lifelong.domains, as configured
    order: tuple[int, ...]  # positions into names, in visiting order
    problems_per_domain: int
    update_every: int

    @property
    def num_problems(self) -> int:
        """Problems in the whole stream."""
        return len(self.order) * self.problems_per_domain

    @property
    def num_cycles(self) -> int:
        """Updates in the whole stream (one after every cycle)."""
        return self.num_problems // self.update_every

    def domain_of(self, index: int) -> str:
        """The domain config name of problem `index`."""
        return self.names[self.order[index // self.problems_per_domain]]

    def block_of(self, index: int) -> int:
        """The position (in visiting order) of problem `index`'s domain block."""
        return index // self.problems_per_domain

    def cycle_range(self, cycle: int) -> range:
        """The stream indices of one cycle."""
        return range(cycle * self.update_every, (cycle + 1) * self.update_every)


def make_stream(lifelong: Any, seed: int) -> Stream:
    """The stream: a pure function of the settings and the seed."""
    names = tuple(str(n) for n in lifelong.domains)
    if lifelong.domain_order == "shuffled":
        order = tuple(int(i) for i in np.random.default_rng(seed).permutation(len(names)))
    else:
        order = tuple(range(len(names)))
    return Stream(names, order, int(lifelong.problems_per_domain), int(lifelong.update_every))


# Overrides of the `domain` group would not reach the stream, which plans lifelong.domains
# with their own configs: refused rather than recorded in run.json as if they had run.
IGNORED_GROUPS = ("domain",)


def override_key(override: str) -> str:
    """The key an override sets (`+features.neighbors=2` -> `features.neighbors`)."""
    return override.split("=", 1)[0].lstrip("+~").split("@", 1)[0]


def check_overrides(overrides: list[str]) -> None:
    """Refuse overrides the stream would silently ignore."""
    for override in overrides:
        key = override_key(override)
        if key.split(".", 1)[0].split("/", 1)[0] in IGNORED_GROUPS:
            raise ConfigError(
                f"'{override}': experiment=lifelong plans the domains of lifelong.domains "
                "with their own configs, so domain settings would not apply; choose the "
                "stream with lifelong.domains=[...]"
            )


# lifelong.model_scope: shared (the paper) | domain (no model shared across domains)
MODEL_SCOPES = ("shared", "domain")


def stream_domain_node(cfg: DictConfig, name: str) -> dict[str, Any]:
    """The resolved config of one stream domain, computing the run's features (with every
    `+features.*` setting, which composing the domain by name would drop), and scoped to
    itself under `model_scope=domain`."""
    node = container(load_option("domain", name))
    features = cfg.get("features")
    if features is not None and "features" in node:
        node["features"] = container(features)
    if OmegaConf.select(cfg, "lifelong.model_scope", default="shared") == "domain":
        node[MODEL_SCOPE_KEY] = name
    return node


def validate(cfg: DictConfig) -> None:
    """Stream sizes, domains, sampler and strategy, before anything runs."""
    life = cfg.lifelong
    names = [str(n) for n in life.domains]
    if not names:
        raise ConfigError("lifelong.domains is empty")
    if len(set(names)) != len(names):
        raise ConfigError(f"lifelong.domains lists a domain twice: {names}")
    if life.domain_order not in DOMAIN_ORDERS:
        raise ConfigError(
            f"unknown lifelong.domain_order '{life.domain_order}' "
            f"(choose from: {', '.join(DOMAIN_ORDERS)})"
        )
    per_domain = positive_int(cfg, "lifelong.problems_per_domain")
    every = positive_int(cfg, "lifelong.update_every")
    positive_int(cfg, "lifelong.workers")
    positive_int(cfg, "lifelong.forgetting_problems")
    positive_int(cfg, "lifelong.max_other_records", minimum=0)
    if life.model_scope not in MODEL_SCOPES:
        raise ConfigError(
            f"unknown lifelong.model_scope '{life.model_scope}' "
            f"(choose from: {', '.join(MODEL_SCOPES)})"
        )
    if per_domain % every:
        raise ConfigError(
            f"lifelong.problems_per_domain ({per_domain}) must be a multiple of "
            f"lifelong.update_every ({every}): cycles never straddle two domains"
        )
    build_strategy(cfg)
    build_trainer_settings(cfg)
    namespaces = set()
    for name in names:
        domain = build_domain(stream_domain_node(cfg, name))
        check_task_generation(domain, f"domain {name}")
        namespaces.add(family_namespace(domain))
        sampler = build_sampler(cfg.sampler, domain)
        if isinstance(sampler, LearnedSampler) and sampler.bank is not None:
            raise ConfigError(
                "experiment=lifelong learns its own samplers: leave sampler.checkpoint null"
            )
    if len(namespaces) > 1:
        families = ", ".join(sorted(n or "planar" for n in namespaces))
        raise ConfigError(
            f"lifelong.domains mixes domain families ({families}); "
            "their controllers cannot share models"
        )


def build_strategy(cfg: DictConfig) -> UpdateStrategy:
    """The configured update strategy."""
    strategy = instantiate(cfg.strategy, "strategy")
    if not isinstance(strategy, UpdateStrategy):
        raise ConfigError(f"strategy {type(strategy).__name__} is not an UpdateStrategy")
    return strategy


# ----- the workspace ----------------------------------------------------------------------
def check_resume(cfg: DictConfig, run_dir: Path) -> None:
    """Everything a resume continues from is there and agrees; else one line naming it.

    The logs must hold at least what state.json says was committed (a shorter log would
    give wrong totals), every committed problem's store file and the committed bank must
    load, and domains.json must be the stream's. Reads only: nothing is written.
    """
    folder = run_dir / "workspace"
    state_path = folder / STATE_FILE
    metrics = run_dir / "metrics.jsonl"
    store = run_dir / "store"
    metric_records = complete_records(metrics)  # read once: counted, then checked
    if not state_path.exists():
        planned = len(metric_records) + len(list(store.glob("problem-*.npz")))
        if planned or (run_dir / "cycles.jsonl").exists():
            what = state_path if folder.is_dir() else folder
            raise ConfigError(
                f"resume=true: {what} is missing, so where the run stopped is unknown "
                f"({metrics.name} and {store.name}/ hold planned problems); start a new run"
            )
        return  # killed before its first problem was committed: it starts from 0
    state = read_state(state_path)
    logs = (
        (metrics, state.problems_done, "problems"),
        (run_dir / "cycles.jsonl", state.updates_done, "updates"),
        (run_dir / "forgetting.jsonl", state.forgetting_done, "forgetting evaluations"),
        (run_dir / PLANS_FILE, state.cumulative_solved, "solved problems"),
    )
    for path, committed, what in logs:
        have = len(metric_records if path == metrics else complete_records(path))
        if have < committed:
            raise ConfigError(
                f"resume=true: {path} holds {have} complete records but {state_path.name} "
                f"committed {committed} {what}; the run cannot be continued correctly"
            )
    if state.problems_done:
        last = metric_records[state.problems_done - 1]
        if last.get("cumulative_samples") != state.cumulative_samples:
            raise ConfigError(
                f"resume=true: {metrics} disagrees with {state_path.name} on the samples "
                f"spent after problem {state.problems_done - 1}"
            )
    if state.problems_done and not store.is_dir():
        raise ConfigError(f"resume=true: the problem store {store} is missing")
    if state.problems_done:
        try:
            ProblemStore(store).load(0, state.problems_done)
        except ValueError as exc:  # DatasetError: a missing or corrupt problem file
            raise ConfigError(f"resume=true: {exc}") from exc
    if state.bank_file is not None:
        try:
            ModelBank.load(folder / state.bank_file)
        except ValueError as exc:  # CheckpointError: missing or corrupt
            raise ConfigError(f"resume=true: {exc}") from exc
    domains = run_dir / DOMAINS_FILE
    try:
        recorded = json.loads(domains.read_text()) if domains.exists() else None
    except (OSError, ValueError) as exc:
        raise ConfigError(f"resume=true: {domains} is not readable JSON") from exc
    names = [str(n) for n in cfg.lifelong.domains]
    current = json.loads(json.dumps({n: stream_domain_node(cfg, n) for n in names}))
    if recorded is not None and recorded != current:
        raise ConfigError(
            f"resume=true: the domain configs differ from those in {domains}: a resumed run "
            "plans in the worlds it started with (start a new run instead)"
        )


# ----- running ----------------------------------------------------------------------------
@dataclass
class Lifelong:
    """Everything one run of the stream holds."""

    cfg: DictConfig
    ctx: RunContext
    stream: Stream
    nodes: dict[str, dict[str, Any]]  # domain config name -> resolved domain config
    controllers: dict[str, Any]
    specs: list[Any]
    strategy: UpdateStrategy
    workspace: Workspace
    positives: str
    competence: CompetenceWeighting | None = None  # an outcome-learning weighting's settings

    @property
    def learns(self) -> bool:
        """Whether the sampler has models to update."""
        return bool(self.specs)


def prepare(cfg: DictConfig, ctx: RunContext) -> Lifelong:
    """Build the stream, the domains' configs, the sampler's needs and the workspace."""
    stream = make_stream(cfg.lifelong, ctx.seed)
    nodes = {name: stream_domain_node(cfg, name) for name in stream.names}
    controllers: dict[str, Any] = {}
    specs: list[Any] = []
    competence = None
    for node in nodes.values():
        domain = build_domain(node)
        controllers.update({controller_key(domain, c): c for c in domain.controllers})
        sampler = build_sampler(cfg.sampler, domain)
        specs = specs or list(required_models(sampler))
        competence = competence or outcome_weighting(sampler)
        close = getattr(domain, "close", None)
        if close is not None:
            close()
    positives = "positive" if cfg.lifelong.partial_plan_positives else "success"
    workspace = Workspace(ctx.run_dir)
    workspace.record_domains(nodes)
    return Lifelong(
        cfg,
        ctx,
        stream,
        nodes,
        controllers,
        specs,
        build_strategy(cfg),
        workspace,
        positives,
        competence,
    )


def new_bank(run: Lifelong) -> ModelBank:
    """An empty bank with the aux normalization of every domain of the stream."""
    cfg, seed = run.cfg, run.ctx.seed
    norms: dict[str, list[float]] = {}
    if run.learns:
        settings = build_aux_norm_settings(cfg)
        for node in run.nodes.values():
            domain = build_domain(node)
            estimate, _, _ = load_or_estimate(
                domain, seed, cfg.aux_norm.cache_dir, settings, config_key(domain, node)
            )
            for key, value in estimate.items():
                norms[f"{domain.name}{NORM_DOMAIN_SEPARATOR}{key}"] = value.tolist()
            close = getattr(domain, "close", None)
            if close is not None:
                close()
    return ModelBank(
        container(cfg.model),
        container(cfg.nsrt),
        norms,
        seed,
        meta={"experiment": "lifelong", "stream": list(run.stream.names)},
    )


def recipe_for(
    run: Lifelong, name: str, bank: ModelBank, weighting_state: dict[str, Any] | None = None
) -> PlanRecipe:
    """How workers rebuild the planner of one domain with the current samplers."""
    life = run.cfg.lifelong
    return PlanRecipe(
        domain=run.nodes[name],
        sampler=container(run.cfg.sampler),
        planner=container(run.cfg.planner),
        bank_state=bank.state() if run.learns else None,
        record_transitions=True,
        include_failures=True,
        max_other_records=int(life.max_other_records),
        weighting_state=weighting_state,
        torch_threads=run.cfg.torch_threads,
        record_plans=True,  # the forgetting eval's recipe too: one cached build serves both
    )


def ledger_of(run: Lifelong, state: StreamState) -> EvidenceLedger | None:
    """The competence evidence of the run as `state` committed it (None without one)."""
    if run.competence is None:
        return None
    return run.competence.new_ledger(state.extra.get(COMPETENCE))


def run(cfg: DictConfig, ctx: RunContext) -> dict[str, Any]:
    """Plan the stream, updating the samplers after every cycle; resumable."""
    seed_everything(ctx.seed, cfg.torch_threads)
    build_model_config(cfg)
    build_nsrt_config(cfg)
    build_planner_config(cfg)
    trainer = build_trainer_settings(cfg)
    life = prepare(cfg, ctx)
    workspace = life.workspace
    state = workspace.load_state()
    workspace.restore(state)
    bank = ModelBank.load(workspace.folder / state.bank_file) if state.bank_file else new_bank(life)
    data = workspace.store.load(0, state.problems_done)
    ledger = ledger_of(life, state)
    logger = build_logger(cfg, ctx.run_dir)
    for record in read_jsonl_lines(workspace.metrics):  # a resumed run's curves start complete
        logger.log(record, step=record["index"])
    for update in workspace.committed_curves():
        log_fit_curves(logger, update["curves"], update["cycle"])
    stream = life.stream
    log.info(
        "lifelong: %d domains x %d problems, update every %d, order %s%s",
        len(stream.order),
        stream.problems_per_domain,
        stream.update_every,
        [stream.names[i] for i in stream.order],
        f"; resuming at problem {state.problems_done}" if state.problems_done else "",
    )
    status = "success"
    try:
        for cycle in range(stream.num_cycles):
            indices = stream.cycle_range(cycle)
            if state.updates_done <= cycle:
                todo = [i for i in indices if i >= state.problems_done]
                if todo:
                    _plan_cycle(life, bank, state, data, todo, cycle, logger, ledger)
                _update(life, bank, state, data, cycle, trainer, logger, ledger)
            if cfg.lifelong.forgetting_eval and indices.stop % stream.problems_per_domain == 0:
                _forgetting(life, bank, state, stream.block_of(indices.stop - 1), ledger)
        summary = write_outputs(life, state)
        logger.log_summary(summary)
        logger.log_figure("figures/lifelong", ctx.run_dir / "lifelong.png")
    except KeyboardInterrupt as exc:
        status = "interrupted"
        raise RunInterrupted(
            f"interrupted after {state.problems_done} of {stream.num_problems} problems and "
            f"{state.updates_done} updates; continue with resume=true "
            f"hydra.run.dir={ctx.run_dir}"
        ) from exc
    finally:
        logger.finish(status)
    return summary


def _plan_cycle(
    run: Lifelong,
    bank: ModelBank,
    state: StreamState,
    data: TransitionDataset,
    todo: list[int],
    cycle: int,
    logger: Any,
    ledger: EvidenceLedger | None = None,
) -> None:
    """Plan the cycle's remaining problems with the samplers of the last update."""
    workspace, stream = run.workspace, run.stream
    by_domain: dict[str, list[int]] = {}
    for index in todo:
        by_domain.setdefault(stream.domain_of(index), []).append(index)
    started = time.perf_counter()
    last_commit = [started]  # the wall clock between commits is planning (and its start-up)

    def commit(outcome: ProblemOutcome) -> None:
        workspace.store.write(outcome.index, outcome.transitions)
        fault_point(f"planned:{outcome.index}")
        data.add(outcome.transitions)
        state.cumulative_samples += outcome.record["num_samples"]
        state.cumulative_solved += int(outcome.record["solved"])
        record = {
            **outcome.record,
            "domain": stream.domain_of(outcome.index),
            "cycle": cycle,
            "cumulative_samples": state.cumulative_samples,
            "cumulative_solved": state.cumulative_solved,
            **run.ctx.identity,
        }
        append_jsonl(workspace.metrics, record)
        fault_point(f"metrics:{outcome.index}")
        if outcome.plan is not None:
            append_jsonl(workspace.plans, stream_plan(run, outcome.plan, cycle))
            fault_point(f"plan:{outcome.index}")
        logger.log(record, step=outcome.index)
        state.problems_done = outcome.index + 1
        state.planning_s += outcome.record["timings"]["total_s"]
        now = time.perf_counter()
        state.planning_wall_s += now - last_commit[0]
        last_commit[0] = now
        if ledger is not None:
            state.extra[COMPETENCE] = ledger.state()  # merged by plan_indices, saved with it
        workspace.save_state(state)

    for name, indices in by_domain.items():
        plan_indices(
            recipe_for(run, name, bank),
            run.ctx.seed,
            STREAM,
            indices,
            workers=int(run.cfg.lifelong.workers),
            on_outcome=commit,
            ledger=ledger,
        )
    done = sum(1 for i in todo if i < state.problems_done)
    log.info(
        "cycle %d (%s): planned %d problems in %.0f s; %d solved so far, %d samples",
        cycle,
        stream.domain_of(todo[0]),
        done,
        time.perf_counter() - started,
        state.cumulative_solved,
        state.cumulative_samples,
    )


def stream_plan(run: Lifelong, entry: dict[str, Any], cycle: int) -> dict[str, Any]:
    """A solved problem's plans.jsonl line: the plan, and where it sits in the stream (its
    `index` is the stream index; (seed, stream, index) regenerate its task)."""
    return {
        **entry,
        "domain_config": run.stream.domain_of(entry["index"]),
        "seed": run.ctx.seed,
        "stream": STREAM,
        "cycle": cycle,
    }


def _update(
    run: Lifelong,
    bank: ModelBank,
    state: StreamState,
    data: TransitionDataset,
    cycle: int,
    trainer: Any,
    logger: Any,
    ledger: EvidenceLedger | None = None,
) -> None:
    """Update the models after a cycle; commit the bank, the cycle record and the state, then
    hand the fits' loss curves to the logger."""
    workspace, stream = run.workspace, run.stream
    indices = stream.cycle_range(cycle)
    started = time.perf_counter()
    reports: list[ModelUpdate] = []
    if run.learns:
        new = data.problems_in(indices.start, indices.stop)
        old = data.problems_below(indices.start)
        reports = update_bank(
            bank,
            new,
            old,
            run.specs,
            run.controllers,
            run.strategy,
            positives=run.positives,
            trainer=trainer,
            salt=f"cycle{cycle}",
            workers=int(run.cfg.lifelong.workers),
        )
        fault_point(f"trained:{cycle}")
    seconds = time.perf_counter() - started
    bank_file = workspace.save_bank(bank, cycle + 1) if run.learns else None
    fault_point(f"bank-saved:{cycle}")
    curves = fit_curves(reports)
    append_jsonl(workspace.curves, {"cycle": cycle, "curves": curves})
    record = {
        "cycle": cycle,
        "after_problem": indices.stop - 1,
        "domain": stream.domain_of(indices.start),
        "strategy": run.strategy.name,
        "models_updated": len(reports),
        "models": [r.entry() for r in reports],
        "records_new": sum(r.new_records for r in reports),
        "records_old": sum(r.old_records for r in reports),
        "gradient_steps": sum(r.steps for r in reports),
        "train_s": seconds,
        **run.ctx.identity,
    }
    append_jsonl(workspace.cycles, record)
    fault_point(f"cycle-logged:{cycle}")
    state.updates_done = cycle + 1
    state.train_s += seconds
    state.bank_file = bank_file
    if ledger is not None:
        ledger.at_update(r.model for r in reports)
        state.extra[COMPETENCE] = ledger.state()
    workspace.save_state(state)
    workspace.drop_old_banks(bank_file)
    log_fit_curves(logger, curves, cycle)
    if reports:
        log.info(
            "update %d: %d models, %d gradient steps, %.1f s",
            cycle,
            len(reports),
            record["gradient_steps"],
            seconds,
        )


def fit_curves(reports: list[ModelUpdate]) -> list[dict[str, Any]]:
    """An update's loss curves in the order they were fitted (a list: JSON objects are
    written with sorted keys, and the order numbers the logger's epochs)."""
    return [
        {"model": r.model, "curve": name, "losses": losses}
        for r in reports
        for name, losses in r.curves.items()
    ]


def log_fit_curves(logger: Any, curves: list[dict[str, Any]], cycle: int) -> None:
    """One update's loss curves, `fit/<kind:key>/<curve>` at that cycle (loggers.py)."""
    logger.log_fits([(c["model"], {c["curve"]: c["losses"]}) for c in curves], cycle)


def _forgetting(
    run: Lifelong,
    bank: ModelBank,
    state: StreamState,
    block: int,
    ledger: EvidenceLedger | None = None,
) -> None:
    """After a domain's block: plan held-out problems of every domain seen so far (with the
    competence evidence so far, frozen: held-out problems teach nothing)."""
    stream, workspace = run.stream, run.workspace
    seen = [stream.names[i] for i in stream.order[: block + 1]]
    # Block b writes one line per domain seen so far: b + 1 lines, (b + 1)(b + 2) / 2 in all.
    written_before = block * (block + 1) // 2
    if state.forgetting_done >= written_before + len(seen):
        return
    for name in seen[state.forgetting_done - written_before :]:
        position = stream.names.index(name)
        frozen = ledger.frozen_state() if ledger is not None else None
        outcomes = plan_indices(
            recipe_for(run, name, bank, frozen),
            run.ctx.seed,
            FORGETTING_STREAM + position,
            range(int(run.cfg.lifelong.forgetting_problems)),
            workers=int(run.cfg.lifelong.workers),
        )
        summary = summarize([o.record for o in outcomes])
        append_jsonl(
            workspace.forgetting,
            {
                "after_block": block,
                "after_domain": stream.names[stream.order[block]],
                "eval_domain": name,
                "num_problems": summary["num_problems"],
                "num_solved": summary["num_solved"],
                "solve_rate": summary["solve_rate"],
                "samples_per_problem": summary["mean_samples_per_attempted"],
                "mean_samples_per_solved": summary["mean_samples_per_solved"],
                **run.ctx.identity,
            },
        )
        state.forgetting_done += 1
        workspace.save_state(state)

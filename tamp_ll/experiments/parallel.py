"""Planning many independent problems, in this process or in worker processes (joblib/loky).

A `PlanRecipe` is everything a worker needs to rebuild the domain, the sampler (with the
bank's weights) and the planner; every problem's task and planner generators come from
(seed, stream, index). Workers run exactly the code the in-process path runs, so metrics are
identical for any worker count (timings aside).

A sampler that learns from the planner's outcomes (the competence weighting) plans each
problem from the posterior its recipe carries, never from an earlier problem of the same
process; given an `EvidenceLedger`, `plan_indices` plans chunk by chunk and merges each
problem's evidence in index order (samplers/competence.py).
"""

from __future__ import annotations

import hashlib
import pickle
import sys
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from tamp_ll.core import interrupts
from tamp_ll.core.interfaces import Domain, Sampler
from tamp_ll.core.keys import generic_key
from tamp_ll.core.seeding import problem_rngs
from tamp_ll.learning.records import (
    TransitionRecord,
    pack_records,
    records_from_result,
    unpack_records,
)
from tamp_ll.planning.sesame import PlannerConfig, PlanResult, SeSamEPlanner
from tamp_ll.samplers.competence import Evidence, EvidenceLedger, outcome_weighting

CHUNKS_PER_WORKER = 4  # smaller batches balance problems of very different cost


@dataclass(frozen=True)
class PlanRecipe:
    """How to build (domain, sampler, planner) for a batch of problems, picklable."""

    domain: dict[str, Any]  # resolved domain config (`_target_` ...)
    sampler: dict[str, Any]  # resolved sampler config
    planner: dict[str, Any]  # PlannerConfig fields
    bank_state: dict[str, Any] | None = None  # ModelBank.state() for learned samplers
    member: str | None = None  # plan this member's problems of a suite domain
    record_transitions: bool = False  # return transition records (features, aux) too
    include_failures: bool = True
    max_other_records: int | None = None
    record_sources: bool = False  # return which component drew each call (reference runs)
    record_plans: bool = False  # return a solved plan's plans.jsonl entry (experiment=verify)
    weighting_state: dict[str, Any] | None = None  # a fitted mixture weighting's state
    torch_threads: int | None = 1
    token: str = field(default="", compare=False)

    def with_token(self) -> PlanRecipe:
        """The recipe with a content hash, so workers rebuild only when it changes.

        The weighting's state is not part of it: a new chunk's posterior is loaded into the
        built sampler, whose bank stays.
        """
        digest = _digest(replace(self, weighting_state=None, token=""))
        return PlanRecipe(**{**self.__dict__, "token": digest})


def _digest(value: Any) -> str:
    return hashlib.sha256(pickle.dumps(value, protocol=4)).hexdigest()[:16]


@dataclass
class ProblemOutcome:
    """One planned problem: its metrics record and (optionally) its transition records."""

    index: int
    domain: str
    record: dict[str, Any]
    transitions: list[TransitionRecord]
    # (controller key, source, features, valid, in the solved plan) per sampler call
    sources: list[tuple[str, str, np.ndarray, bool, bool]] = field(default_factory=list)
    evidence: Evidence | None = None  # an outcome-learning weighting's evidence of the problem
    plan: dict[str, Any] | None = None  # the solved plan's plans.jsonl entry (record_plans)

    def __getstate__(self) -> dict[str, Any]:
        """Pickled with the records as columns (a worker's outcome: much cheaper to send)."""
        return {**self.__dict__, "transitions": pack_records(self.transitions)}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update({**state, "transitions": unpack_records(state["transitions"])})


@dataclass
class Built:
    """A recipe's live objects."""

    domain: Domain
    sampler: Sampler
    planner: SeSamEPlanner
    weighting_digest: str | None = None  # the weighting state loaded last


_BUILT: dict[str, Built] = {}


def build(recipe: PlanRecipe) -> Built:
    """The (cached) domain, sampler and planner of a recipe in this process."""
    built = _BUILT.get(recipe.token) if recipe.token else None
    if built is not None:
        _load_weighting(built, recipe)
        return built
    from tamp_ll.experiments.common import build_domain, build_sampler
    from tamp_ll.models.bank import ModelBank

    domain = build_domain(recipe.domain)
    bank = ModelBank.from_state(recipe.bank_state) if recipe.bank_state is not None else None
    kwargs = {"bank": bank} if bank is not None else {}
    sampler = build_sampler(recipe.sampler, domain, **kwargs)
    built = Built(domain, sampler, SeSamEPlanner(domain, PlannerConfig(**recipe.planner)))
    _load_weighting(built, recipe)
    if recipe.token:
        _BUILT.clear()  # one recipe at a time per process: old banks are dropped
        _BUILT[recipe.token] = built
    return built


def _load_weighting(built: Built, recipe: PlanRecipe) -> None:
    """Load the recipe's weighting state (once per state). An outcome-learning weighting
    without one plans every problem from an empty posterior, whatever ran before."""
    state = recipe.weighting_state
    if state is None and outcome_weighting(built.sampler) is not None:
        state = {"posterior": {}, "carry_over": False}
    if state is None:
        return
    digest = _digest(state)
    if digest != built.weighting_digest:
        built.sampler.weighting.load_state(state)
        built.weighting_digest = digest


def plan_one(
    built: Built, recipe: PlanRecipe, seed: int, stream: int, index: int
) -> tuple[ProblemOutcome, PlanResult, Any]:
    """Plan problem `index` of a stream; returns the outcome, the result and the task."""
    from tamp_ll.experiments.common import problem_record

    task_rng, plan_rng = problem_rngs(seed, index, stream)
    domain = built.domain
    if recipe.member is not None:
        task = domain.sample_task_from(recipe.member, task_rng)
    else:
        task = domain.sample_task(task_rng)
    result = built.planner.solve(task, built.sampler, plan_rng)
    name = task.domain or domain.name
    transitions: list[TransitionRecord] = []
    if recipe.record_transitions:
        keep_rng = np.random.default_rng([seed, stream, index, 2])
        transitions = records_from_result(
            domain,
            task,
            result,
            recipe.include_failures,
            recipe.max_other_records,
            keep_rng,
            problem=index,
        )
    outcome = ProblemOutcome(index, name, problem_record(index, name, result), transitions)
    if recipe.record_plans and result.solved:
        from tamp_ll.experiments.verify import plan_entry

        outcome.plan = plan_entry(index, domain, task, result)
    competence = outcome_weighting(built.sampler)
    if competence is not None:
        outcome.evidence = competence.problem_evidence()
    if recipe.record_sources:
        in_plan = set(result.plan_attempts) if result.solved else set()
        for i, attempt in enumerate(result.attempts):
            op = attempt.ground_op
            x = domain.features(attempt.state, op.objects) if attempt.valid else np.empty(0)
            outcome.sources.append(
                (generic_key(domain, op), attempt.source, x, attempt.valid, i in in_plan)
            )
    return outcome, result, task


def _plan_batch(
    recipe: PlanRecipe, seed: int, stream: int, indices: Sequence[int]
) -> list[ProblemOutcome]:
    _set_torch_threads(recipe)
    built = build(recipe)
    _set_torch_threads(recipe)  # building a learned sampler imports torch
    return [plan_one(built, recipe, seed, stream, i)[0] for i in indices]


def _set_torch_threads(recipe: PlanRecipe) -> None:
    """The recipe's torch thread count, once torch is in use: a worker planning with the
    uniform or hand-crafted sampler never imports torch (1.5-3 s of its start-up)."""
    if recipe.torch_threads and "torch" in sys.modules:
        import torch

        torch.set_num_threads(int(recipe.torch_threads))


def _batches(indices: Sequence[int], workers: int) -> list[list[int]]:
    size = max(1, -(-len(indices) // (workers * CHUNKS_PER_WORKER)))
    return [list(indices[i : i + size]) for i in range(0, len(indices), size)]


def plan_indices(
    recipe: PlanRecipe,
    seed: int,
    stream: int,
    indices: Sequence[int],
    workers: int = 1,
    on_outcome: Callable[[ProblemOutcome], None] | None = None,
    ledger: EvidenceLedger | None = None,
) -> list[ProblemOutcome]:
    """Plan the problems `indices` of a stream, in order of index.

    `on_outcome` is called in index order as soon as every earlier problem is done, so a
    caller can write results as they come (and keep them if interrupted). With a `ledger`,
    each chunk is planned from the ledger's posterior at its start, and every problem's
    evidence is merged into the ledger (in index order) before `on_outcome` sees it.
    """
    if ledger is None:
        return _plan_indices(recipe, seed, stream, indices, workers, on_outcome)
    outcomes: list[ProblemOutcome] = []

    def merge(outcome: ProblemOutcome) -> None:
        ledger.add(outcome.index, outcome.evidence or {})
        if on_outcome is not None:
            on_outcome(outcome)

    for chunk in ledger.chunks(list(indices)):
        chunk_recipe = replace(recipe, weighting_state=ledger.planning_state())
        outcomes += _plan_indices(chunk_recipe, seed, stream, chunk, workers, merge)
    return outcomes


def _plan_indices(
    recipe: PlanRecipe,
    seed: int,
    stream: int,
    indices: Sequence[int],
    workers: int,
    on_outcome: Callable[[ProblemOutcome], None] | None,
) -> list[ProblemOutcome]:
    recipe = recipe.with_token()
    indices = list(indices)
    outcomes: list[ProblemOutcome] = []

    def emit(batch: list[ProblemOutcome]) -> None:
        for outcome in batch:
            with interrupts.deferred():  # a Ctrl-C lands after the commit, never inside it
                outcomes.append(outcome)
                if on_outcome is not None:
                    on_outcome(outcome)

    if workers <= 1 or len(indices) <= 1:
        built = build(recipe)
        for index in indices:
            with interrupts.deferred():
                emit([plan_one(built, recipe, seed, stream, index)[0]])
        return outcomes
    from joblib import Parallel, delayed

    batches = _batches(indices, workers)
    runner = Parallel(n_jobs=workers, backend="loky", return_as="generator")
    results: Iterator[list[ProblemOutcome]] = runner(
        delayed(_plan_batch)(recipe, seed, stream, batch) for batch in batches
    )
    for batch in results:  # the generator yields in submission order
        emit(batch)
    return outcomes

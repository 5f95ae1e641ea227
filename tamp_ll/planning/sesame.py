"""SeSamE bilevel planning (Algorithm 1 of the paper; semantics in docs/architecture.md)."""

from __future__ import annotations

import time
from collections import Counter
from dataclasses import dataclass, field

import numpy as np

from tamp_ll.core import interrupts
from tamp_ll.core.interfaces import Domain, SampleOutcome, Sampler
from tamp_ll.core.structs import GroundAtom, GroundOperator, Skeleton, State, Task
from tamp_ll.planning.skeletons import SkeletonCache, SkeletonGenerator
from tamp_ll.planning.task_planners import TASK_PLANNERS, TaskPlanner, make_task_planner


class PlannerConfigError(ValueError):
    """An impossible planner setting."""


@dataclass(frozen=True)
class PlannerConfig:
    """Sample budgets, the step check and the skeleton backend."""

    max_samples_total: int | None = 10_000  # B; None = unbounded
    max_samples_per_step: int = 100  # M
    max_skeletons: int = 1  # N
    task_planner: str = "pyperplan"
    # A step must reach every atom the skeleton predicts there (predicators'
    # `sesame_check_expected_atoms`), not only its add effects.
    check_expected_atoms: bool = False

    def __post_init__(self) -> None:
        budget, per_step = self.max_samples_total, self.max_samples_per_step
        if budget is not None and (not isinstance(budget, int) or budget <= 0):
            raise PlannerConfigError(
                f"planner.max_samples_total must be a positive integer or null, got {budget}"
            )
        if not isinstance(per_step, int) or per_step <= 0:
            raise PlannerConfigError(
                f"planner.max_samples_per_step must be a positive integer, got {per_step}"
            )
        if budget is not None and per_step > budget:
            raise PlannerConfigError(
                f"planner.max_samples_per_step (M={per_step}) exceeds "
                f"planner.max_samples_total (B={budget})"
            )
        if not isinstance(self.max_skeletons, int) or self.max_skeletons <= 0:
            raise PlannerConfigError(
                f"planner.max_skeletons must be a positive integer, got {self.max_skeletons}"
            )
        if not isinstance(self.check_expected_atoms, bool):
            raise PlannerConfigError(
                "planner.check_expected_atoms must be true or false, "
                f"got {self.check_expected_atoms!r}"
            )
        if self.task_planner not in TASK_PLANNERS:
            raise PlannerConfigError(
                f"unknown planner.task_planner '{self.task_planner}' "
                f"(choose from: {', '.join(TASK_PLANNERS)})"
            )


@dataclass(frozen=True)
class SampleAttempt:
    """One sampler call: where it was made, what it proposed and whether the step passed."""

    skeleton_index: int
    step: int
    ground_op: GroundOperator
    state: State
    params: np.ndarray
    source: str
    valid: bool
    cost: int = 1  # samples spent: the params it tested (samplers/base.py's cost rule)


@dataclass(frozen=True)
class Timings:
    """Seconds spent per phase of one planning call."""

    task_planning_s: float = 0.0
    sampling_s: float = 0.0
    simulation_s: float = 0.0
    total_s: float = 0.0

    @property
    def bookkeeping_s(self) -> float:
        """Time not spent in task planning, sampling or simulation."""
        return max(0.0, self.total_s - self.task_planning_s - self.sampling_s - self.simulation_s)

    def as_dict(self) -> dict[str, float]:
        """JSON-able dictionary."""
        return {
            "task_planning_s": self.task_planning_s,
            "sampling_s": self.sampling_s,
            "simulation_s": self.simulation_s,
            "bookkeeping_s": self.bookkeeping_s,
            "total_s": self.total_s,
        }


@dataclass(frozen=True)
class PlanResult:
    """Outcome of planning one task."""

    solved: bool
    skeleton: Skeleton | None
    params: list[np.ndarray]
    states: list[State]
    num_samples: int  # budget accounting: a failed problem counts B when B is finite
    # Samples actually spent (samplers/base.py, "What counts as a sample"): every counted
    # call's cost, plus the tries of a call that would have crossed B (`overrun`).
    num_samples_drawn: int
    num_skeletons: int
    timings: Timings
    attempts: list[SampleAttempt] = field(repr=False)
    plan_attempts: list[int] = field(repr=False)  # indices into attempts of the final plan
    failure_reason: str | None = None
    # Unsolved problems: attempt indices of the longest valid prefix any refinement reached.
    partial_plan_attempts: list[int] = field(default_factory=list, repr=False)
    # (source, cost) of the call that reported more than was left of B: its tries were
    # spent, so they are drawn, but it was not simulated, so it is in no attempt.
    overrun: tuple[str, int] | None = None

    @property
    def plan_length(self) -> int:
        """Number of steps of the solution (0 if unsolved)."""
        return len(self.params) if self.solved else 0

    @property
    def source_counts(self) -> dict[str, int]:
        """How many samples each component produced (they sum to `num_samples_drawn`)."""
        counts: Counter[str] = Counter()
        for attempt in self.attempts:
            counts[attempt.source] += attempt.cost
        if self.overrun is not None:
            counts[self.overrun[0]] += self.overrun[1]
        return dict(sorted(counts.items()))

    @property
    def plan_steps(self) -> list[tuple[GroundOperator, np.ndarray, State]]:
        """(ground op, params, resulting state) per step of the solution."""
        if not self.solved or self.skeleton is None:
            return []
        return list(zip(self.skeleton, self.params, self.states[1:], strict=True))


@dataclass
class _Search:
    """Mutable per-problem bookkeeping shared by the refinements of one `solve` call."""

    attempts: list[SampleAttempt] = field(default_factory=list)
    spent: int = 0  # samples spent so far (the budget B counts these)
    overrun: tuple[str, int] | None = None  # the call that would have crossed B
    longest_prefix: list[int] = field(default_factory=list)  # attempt indices
    sampling: float = 0.0
    simulation: float = 0.0
    task_planning: float = 0.0


class SeSamEPlanner:
    """Search a skeleton, then sample and simulate its steps with backtracking."""

    def __init__(
        self,
        domain: Domain,
        config: PlannerConfig,
        cache: SkeletonCache | None = None,
        backend: TaskPlanner | None = None,
    ) -> None:
        self.domain = domain
        self.config = config
        self.cache = cache if cache is not None else SkeletonCache()
        self.backend = backend if backend is not None else make_task_planner(config.task_planner)

    def skeletons(self, task: Task) -> SkeletonGenerator:
        """Skeleton generator for a task."""
        return SkeletonGenerator(
            self.domain.name,
            self.domain.types,
            self.domain.predicates,
            self.domain.operators,
            task.objects,
            self.domain.abstract(task.init),
            task.goal,
            self.backend,
            self.cache,
        )

    def solve(self, task: Task, sampler: Sampler, rng: np.random.Generator) -> PlanResult:
        """Plan for one task within the sample budget.

        Ctrl-C waits for a safe point here (before each sampler call): the worlds run
        Python callbacks from C, where an interrupt raised at once would be dropped.
        """
        with interrupts.deferred():
            return self._solve(task, sampler, rng)

    def _solve(self, task: Task, sampler: Sampler, rng: np.random.Generator) -> PlanResult:
        start = time.perf_counter()
        search = _Search()
        budget = self.config.max_samples_total
        sampler.use_budgets(self.config.max_samples_per_step, budget)
        sampler.reset()
        t0 = time.perf_counter()
        generator = self.skeletons(task)
        search.task_planning += time.perf_counter() - t0

        skeleton: Skeleton | None = None
        outcome: tuple[list[State], list[np.ndarray], list[int]] | None = None
        reason = "no_skeleton"
        tried = 0
        for index in range(self.config.max_skeletons):
            t0 = time.perf_counter()
            candidate = generator.get(index)
            # Look one ahead: only the last available skeleton keeps its first step alive.
            has_next = (
                index + 1 < self.config.max_skeletons and generator.get(index + 1) is not None
            )
            search.task_planning += time.perf_counter() - t0
            if candidate is None:
                break
            skeleton, tried = candidate, index + 1
            exhaustible = budget is None or has_next
            outcome, reason = self._refine(task, index, skeleton, sampler, rng, search, exhaustible)
            if outcome is not None or reason == "budget":
                break

        solved = outcome is not None
        states, params, chosen = outcome if outcome is not None else ([], [], [])
        sampler.observe_plan(chosen)
        counted = search.spent if solved or budget is None else budget
        drawn = search.spent + (search.overrun[1] if search.overrun is not None else 0)
        timings = Timings(
            task_planning_s=search.task_planning,
            sampling_s=search.sampling,
            simulation_s=search.simulation,
            total_s=time.perf_counter() - start,
        )
        return PlanResult(
            solved=solved,
            skeleton=skeleton,
            params=params,
            states=states,
            num_samples=counted,
            num_samples_drawn=drawn,
            num_skeletons=tried,
            timings=timings,
            attempts=search.attempts,
            plan_attempts=chosen,
            failure_reason=None if solved else reason,
            partial_plan_attempts=[] if solved else search.longest_prefix,
            overrun=search.overrun,
        )

    def _refine(
        self,
        task: Task,
        skeleton_index: int,
        skeleton: Skeleton,
        sampler: Sampler,
        rng: np.random.Generator,
        search: _Search,
        first_step_exhaustible: bool,
    ) -> tuple[tuple[list[State], list[np.ndarray], list[int]] | None, str]:
        """Refine one skeleton; returns (states, params, attempt indices) or None and why."""
        n = len(skeleton)
        budget = self.config.max_samples_total
        per_step = self.config.max_samples_per_step
        attempts = search.attempts
        states: list[State] = [task.init] + [task.init] * n
        chosen_params: list[np.ndarray] = [np.empty(0)] * n
        chosen_attempts = [-1] * n
        counts = [0] * n
        # decided[i]: whether the call that made states[i] has had its next-step outcome
        # reported (observe_next); the initial state has no such call.
        decided = [True] * n
        if n == 0:
            solved = task.goal <= self.domain.abstract(task.init)
            return (([task.init], [], []), "") if solved else (None, "unreachable_goal")
        expected = (
            self._expected_atoms(task, skeleton) if self.config.check_expected_atoms else None
        )
        i = 0
        while i < n:
            if budget is not None and search.spent >= budget:
                return None, "budget"
            interrupts.check()  # the safe point of every sampler call
            op = skeleton[i]
            left = None if budget is None else budget - search.spent
            t0 = time.perf_counter()
            raw, source, cost = sampler.sample_with_cost(states[i], op, rng, max_cost=left)
            t1 = time.perf_counter()
            if left is not None and cost > left:
                # A call that would cross B ends the search. It is not simulated (no attempt,
                # no record, no outcome reported) and a failure is charged B, but the tries
                # it reports were spent, so they are drawn (`PlanResult.overrun`).
                search.sampling += t1 - t0
                search.overrun = (source, cost)
                return None, "budget"
            params = op.controller.clip(raw)
            next_state = self.domain.step(states[i], op, params)
            required = op.add_effects if expected is None else expected[i + 1]
            valid = next_state is not None and self._passes(next_state, required, task, i == n - 1)
            search.sampling += t1 - t0
            search.simulation += time.perf_counter() - t1
            search.spent += cost
            sampler.observe(SampleOutcome(op, source, valid, cost))  # only counted calls
            counts[i] += 1
            attempts.append(
                SampleAttempt(skeleton_index, i, op, states[i], params, source, valid, cost)
            )
            if valid:
                assert next_state is not None
                if not decided[i]:
                    sampler.observe_next(chosen_attempts[i - 1], True)
                    decided[i] = True
                states[i + 1] = next_state
                chosen_params[i] = params
                chosen_attempts[i] = len(attempts) - 1
                if i == n - 1:
                    sampler.observe_next(chosen_attempts[i], True)  # it completes the plan
                else:
                    decided[i + 1] = False
                i += 1
                if i > len(search.longest_prefix):
                    search.longest_prefix = chosen_attempts[:i]
                continue
            # Backtrack past every step that has used up its M samples.
            while counts[i] >= per_step:
                counts[i] = 0
                if not decided[i]:  # the state the call before made is a dead end
                    sampler.observe_next(chosen_attempts[i - 1], False)
                    decided[i] = True
                if i == 0:
                    if first_step_exhaustible:
                        return None, "skeleton_exhausted"
                    break  # with a finite B the first step is never exhausted
                i -= 1
        return (states, chosen_params, chosen_attempts), ""

    def _passes(
        self, state: State, required: frozenset[GroundAtom], task: Task, last: bool
    ) -> bool:
        atoms = self.domain.abstract(state)
        return required <= atoms and (not last or task.goal <= atoms)

    def _expected_atoms(self, task: Task, skeleton: Skeleton) -> list[frozenset[GroundAtom]]:
        """The abstract states the skeleton predicts: the initial atoms, then each step's
        delete and add effects applied in turn."""
        atoms = [self.domain.abstract(task.init)]
        for op in skeleton:
            atoms.append((atoms[-1] - op.delete_effects) | op.add_effects)
        return atoms

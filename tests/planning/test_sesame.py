"""SeSamE counting, per-step limit M, total bound B, backtracking and N skeletons."""

import numpy as np
import pytest

from tamp_ll.planning import PlannerConfig, PlannerConfigError, SeSamEPlanner
from tests.helpers.toy_domain import InOrderPlanner, ScriptedSampler, ToyDomain

PASS, FAIL = 0.9, 0.1


def _solve(num_slots, scripts, blocked=(), **config):
    domain = ToyDomain(num_slots, blocked)
    planner = SeSamEPlanner(domain, PlannerConfig(**config), backend=InOrderPlanner(num_slots))
    sampler = ScriptedSampler(scripts)
    task = domain.sample_task(np.random.default_rng(0))
    return planner.solve(task, sampler, np.random.default_rng(0)), sampler


def test_every_sampler_call_counts_and_backtracking_resamples_previous_step():
    # s1 fails M=3 times -> backtrack, s0 resampled (2nd call), then s1 passes on its 3rd try.
    result, sampler = _solve(
        2,
        {"s0": [PASS, PASS], "s1": [FAIL, FAIL, FAIL, FAIL, FAIL, PASS]},
        max_samples_total=None,
        max_samples_per_step=3,
    )
    assert result.solved
    assert result.num_samples == result.num_samples_drawn == 1 + 3 + 1 + 3
    assert sampler.calls == {"s0": 2, "s1": 6}
    assert [a.step for a in result.attempts] == [0, 1, 1, 1, 0, 1, 1, 1]
    assert result.plan_attempts == [4, 7]
    assert result.plan_length == 2
    assert [p[0] for p in result.params] == [PASS, PASS]


def test_simulator_failure_and_add_effect_failure_both_count():
    # s1 is blocked in the simulator: every sample fails; with no bound the search exhausts.
    result, _ = _solve(
        2, {"s0": [PASS], "s1": [PASS]}, blocked=[1], max_samples_total=None, max_samples_per_step=2
    )
    assert not result.solved
    # For each of M=2 samples of s0: 1 + M samples of s1.
    assert result.num_samples_drawn == 2 * (1 + 2)
    assert result.failure_reason == "skeleton_exhausted"


def test_exhaustive_backtracking_over_three_steps_counts_m_cubed_tree():
    result, sampler = _solve(
        3,
        {"s0": [PASS], "s1": [PASS], "s2": [FAIL]},
        max_samples_total=None,
        max_samples_per_step=2,
    )
    assert not result.solved
    # Each s0 sample (2) -> each s1 sample (2) -> 2 failing s2 samples: 2 * (1 + 2 * (1 + 2)).
    assert result.num_samples_drawn == 14
    assert sampler.calls == {"s0": 2, "s1": 4, "s2": 8}


def test_finite_budget_stops_search_and_failed_problem_counts_budget():
    result, _ = _solve(
        3,
        {"s0": [PASS], "s1": [PASS], "s2": [FAIL]},
        max_samples_total=50,
        max_samples_per_step=2,
    )
    assert not result.solved
    assert result.num_samples_drawn == 50
    assert result.num_samples == 50
    assert result.failure_reason == "budget"


def test_first_step_is_never_exhausted_with_finite_budget():
    # s0 passes only on its 7th draw; M=3 would exhaust it, but B is finite.
    script = {"s0": [FAIL] * 6 + [PASS]}
    result, _ = _solve(1, script, max_samples_total=100, max_samples_per_step=3)
    assert result.solved and result.num_samples == 7
    unbounded, _ = _solve(1, script, max_samples_total=None, max_samples_per_step=3)
    assert not unbounded.solved and unbounded.num_samples_drawn == 3


def test_budget_counts_samples_across_backtracking():
    # s1 needs 4 draws with M=3: 1 + 3 (backtrack) + 1 + 1 = 6 samples; B=5 cuts it off.
    scripts = {"s0": [PASS], "s1": [FAIL, FAIL, FAIL, PASS]}
    solved, _ = _solve(2, scripts, max_samples_total=6, max_samples_per_step=3)
    assert solved.solved and solved.num_samples == 6
    cut, _ = _solve(2, scripts, max_samples_total=5, max_samples_per_step=3)
    assert not cut.solved and cut.num_samples == 5


def test_source_counts_and_timings_are_recorded():
    result, _ = _solve(2, {"s0": [PASS], "s1": [FAIL, PASS]}, max_samples_per_step=3)
    assert result.source_counts == {"script_s0": 1, "script_s1": 2}
    t = result.timings
    assert t.total_s >= t.sampling_s + t.simulation_s + t.task_planning_s - 1e-9
    assert min(t.sampling_s, t.simulation_s, t.task_planning_s) >= 0


@pytest.mark.parametrize(
    "config, message",
    [
        ({"max_samples_total": 0}, "max_samples_total"),
        ({"max_samples_total": -5}, "max_samples_total"),
        ({"max_samples_per_step": 0}, "max_samples_per_step"),
        ({"max_samples_total": 10, "max_samples_per_step": 11}, "exceeds"),
        ({"max_skeletons": 0}, "max_skeletons"),
        ({"task_planner": "astar"}, "task_planner"),
    ],
)
def test_impossible_planner_configs_are_rejected(config, message):
    with pytest.raises(PlannerConfigError, match=message):
        PlannerConfig(**config)


def test_exhausted_skeleton_moves_on_to_the_next_one():
    # Skeleton 1 = [s0, s1]: s0 fails M=2 times, so (not being the last skeleton) it is
    # abandoned; skeleton 2 = [s1, s0] then passes with one sample each.
    scripts = {"s0": [FAIL, FAIL, PASS], "s1": [PASS]}
    result, _ = _solve(2, scripts, max_samples_total=100, max_samples_per_step=2, max_skeletons=2)
    assert result.solved
    assert result.num_skeletons == 2
    assert result.num_samples == 4
    assert [a.skeleton_index for a in result.attempts] == [0, 0, 1, 1]
    assert [op.objects[0].name for op in result.skeleton] == ["s1", "s0"]
    # With one skeleton the same script keeps resampling the first step instead.
    single, _ = _solve(2, scripts, max_samples_total=100, max_samples_per_step=2)
    assert single.solved and single.num_skeletons == 1 and single.num_samples == 4


def test_skeleton_cache_reuses_plans_for_equal_abstract_problems():
    domain = ToyDomain(2)
    backend = InOrderPlanner(2)
    planner = SeSamEPlanner(domain, PlannerConfig(), backend=backend)
    for seed in range(3):
        task = domain.sample_task(np.random.default_rng(seed))
        planner.solve(task, ScriptedSampler({"s0": [PASS], "s1": [PASS]}), np.random.default_rng(0))
    assert backend.calls == 1
    assert planner.cache.hits == 2 and planner.cache.misses == 1


class CostlySampler(ScriptedSampler):
    """Every call spends `cost` samples; `honours_cap` stops them at the planner's `max_cost`."""

    def __init__(self, scripts, cost, honours_cap):
        super().__init__(scripts)
        self.cost, self.honours_cap, self.caps = cost, honours_cap, []

    def sample_with_cost(self, state, ground_op, rng, max_cost=None):
        self.caps.append(max_cost)
        params, source = self.sample(state, ground_op, rng)
        capped = self.honours_cap and max_cost is not None
        return params, source, min(self.cost, max_cost) if capped else self.cost


def _solve_costly(cost, honours_cap, **config):
    domain = ToyDomain(2)
    planner = SeSamEPlanner(domain, PlannerConfig(**config), backend=InOrderPlanner(2))
    sampler = CostlySampler({"s0": [PASS], "s1": [PASS]}, cost, honours_cap)
    task = domain.sample_task(np.random.default_rng(0))
    return planner.solve(task, sampler, np.random.default_rng(0)), sampler


def test_no_record_is_charged_more_than_the_budget():
    # B = 5, 3 samples per call: the second call would bring the total to 6 > B. It is not
    # simulated and the failure is charged B, but its 3 tries were spent: drawn 6.
    ignored, sampler = _solve_costly(3, False, max_samples_total=5, max_samples_per_step=5)
    assert sampler.caps == [5, 2]
    assert not ignored.solved and ignored.failure_reason == "budget"
    assert ignored.num_samples == 5 and ignored.num_samples_drawn == 6
    assert len(ignored.attempts) == 1 and ignored.overrun == ("script_s1", 3)
    assert ignored.source_counts == {"script_s0": 3, "script_s1": 3}
    # A sampler that stops its internal tries at the remaining budget solves within B.
    capped, sampler = _solve_costly(3, True, max_samples_total=5, max_samples_per_step=5)
    assert sampler.caps == [5, 2]
    assert capped.solved and capped.num_samples == capped.num_samples_drawn == 5
    assert capped.overrun is None
    assert [a.cost for a in capped.attempts] == [3, 2]
    # Without a budget the sampler is never capped.
    free, sampler = _solve_costly(3, True, max_samples_total=None)
    assert sampler.caps == [None, None] and free.solved and free.num_samples == 6


SPILL = 0.99


class SpillingToyDomain(ToyDomain):
    """Filling a slot above 0.95 also empties the slot before it."""

    def step(self, state, ground_op, params):
        after = super().step(state, ground_op, params)
        index = self.slots.index(ground_op.objects[0])
        if after is None or params[0] < 0.95 or index == 0:
            return after
        return after.with_updates({self.slots[index - 1]: np.array([0.0, 0.0])})


def test_expected_atom_check_rejects_a_step_that_undoes_an_earlier_one():
    # s1's first sample spills: Done(s1) holds but Done(s0), expected there, does not.
    scripts = {"s0": [PASS], "s1": [SPILL, PASS], "s2": [PASS]}
    domain = SpillingToyDomain(3)
    counts = {}
    for check in (False, True):
        config = PlannerConfig(max_samples_per_step=2, check_expected_atoms=check)
        planner = SeSamEPlanner(domain, config, backend=InOrderPlanner(3))
        task = domain.sample_task(np.random.default_rng(0))
        result = planner.solve(task, ScriptedSampler(scripts), np.random.default_rng(0))
        assert result.solved
        counts[check] = ([a.step for a in result.attempts], [a.valid for a in result.attempts])
    # Add effects only: the spill passes, s2 then misses the goal M = 2 times, s1 resamples.
    assert counts[False] == ([0, 1, 2, 2, 1, 2], [True, True, False, False, True, True])
    # Expected atoms: the spill fails at once and s1 resamples.
    assert counts[True] == ([0, 1, 1, 2], [True, False, True, True])
    with pytest.raises(PlannerConfigError, match="check_expected_atoms"):
        PlannerConfig(check_expected_atoms="false")


class NextRecorder(ScriptedSampler):
    """A scripted sampler that records the planner's next-step reports."""

    def __init__(self, scripts) -> None:
        super().__init__(scripts)
        self.reports: list[tuple[int, bool]] = []

    def observe_next(self, position: int, next_passed: bool) -> None:
        self.reports.append((position, next_passed))


@pytest.mark.parametrize(
    "budget, reports",
    [
        # s0 passes (0); s1 fails M = 2 times: call 0 made a dead end. s0 passes again (3),
        # s1 passes (4): call 3 was useful; s2 passes (5): 4 was useful, 5 completes the plan.
        (None, [(0, False), (3, True), (4, True), (5, True)]),
        (3, [(0, False)]),  # B = 3 ends the search right after the dead end is known
        (2, []),  # B = 2 ends it while call 0's next step has a call left: undecided
    ],
)
def test_next_step_outcomes_are_reported_once_when_the_search_decides_them(budget, reports):
    domain = ToyDomain(3)
    planner = SeSamEPlanner(
        domain,
        PlannerConfig(max_samples_total=budget, max_samples_per_step=2),
        backend=InOrderPlanner(3),
    )
    sampler = NextRecorder({"s0": [PASS], "s1": [FAIL, FAIL, PASS], "s2": [PASS]})
    result = planner.solve(domain.sample_task(np.random.default_rng(0)), sampler,
                           np.random.default_rng(0))  # fmt: skip
    assert sampler.reports == reports
    assert result.solved == (budget is None)
    if budget is None:
        assert [a.step for a in result.attempts] == [0, 1, 1, 0, 1, 2]

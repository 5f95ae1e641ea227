"""`experiment=diagnose`'s usefulness measures, on hand-built toy plans: the dead-end states
of planning's calls and the next-step probe after valid proposals."""

from __future__ import annotations

import numpy as np
import pytest

from tamp_ll.core import State
from tamp_ll.experiments.diagnose import (
    ControllerStats,
    NextStepProbe,
    ValidProposal,
    count_dead_ends,
)
from tamp_ll.planning import PlannerConfig, SeSamEPlanner
from tamp_ll.samplers.uniform import UniformSampler
from tests.helpers.toy_domain import InOrderPlanner, ScriptedSampler, ToyDomain

PASS, FAIL = 0.9, 0.1


def _plan(num_slots, scripts, per_step, budget=None, domain=None):
    domain = domain or ToyDomain(num_slots)
    config = PlannerConfig(max_samples_total=budget, max_samples_per_step=per_step)
    planner = SeSamEPlanner(domain, config, backend=InOrderPlanner(num_slots))
    task = domain.sample_task(np.random.default_rng(0))
    return planner, task, planner.solve(task, ScriptedSampler(scripts), np.random.default_rng(0))


def _dead_ends(result, per_step):
    counts = count_dead_ends(result.attempts, per_step, lambda op: op.controller.name)
    assert list(counts) == ["Fill"]
    c = counts["Fill"]
    return c.states, c.dead_ends, c.unfinished, c.calls, c.dead_end_calls


def test_a_state_whose_m_calls_all_fail_is_a_dead_end():
    # M = 2: s0 passes; s1 fails twice at that state (a dead end); s0 resamples at the
    # initial state (its second call, which passes) and s1 passes at the new state.
    _, _, result = _plan(2, {"s0": [PASS], "s1": [FAIL, FAIL, PASS]}, per_step=2)
    assert result.solved
    assert [(a.step, a.valid) for a in result.attempts] == [
        (0, True),
        (1, False),
        (1, False),
        (0, True),
        (1, True),
    ]
    # States: the initial one (2 calls, both passed), s1's first (dead), s1's second.
    assert _dead_ends(result, 2) == (3, 1, 0, 5, 2)


def test_a_state_the_budget_cuts_off_is_unfinished_not_a_dead_end():
    # As above with B = 5: the 5th call fails at s1's second state and the budget ends it.
    _, _, result = _plan(2, {"s0": [PASS], "s1": [FAIL]}, per_step=2, budget=5)
    assert not result.solved and len(result.attempts) == 5
    assert _dead_ends(result, 2) == (2, 1, 1, 5, 2)


def test_the_first_step_under_a_finite_budget_counts_a_state_per_m_calls():
    # One slot, never passing, M = 2, B = 5: the planner resets the first step's count
    # after each M calls at the same state, so the 5 calls are 2 dead ends and one cut off.
    _, _, result = _plan(1, {"s0": [FAIL]}, per_step=2, budget=5)
    assert len(result.attempts) == 5
    assert _dead_ends(result, 2) == (2, 2, 1, 5, 4)


class AnyFillToy(ToyDomain):
    """Any param fills an unblocked slot (so a next step is feasible iff its slot is free)."""

    def step(self, state, ground_op, params):
        return super().step(state, ground_op, np.array([1.0]))


def test_the_next_step_probe_follows_each_valid_proposal_to_the_skeletons_next_step():
    domain = AnyFillToy(2)
    planner, task, result = _plan(2, {"s0": [PASS], "s1": [PASS]}, per_step=3, domain=domain)
    assert result.solved and len(result.attempts) == 2
    s0, s1 = domain.slots

    def after(s0_value, s1_blocked):
        return State({s0: np.array([s0_value, 0.0]), s1: np.array([0.0, s1_blocked])})

    free, blocked, s0_undone = after(1.0, 0.0), after(1.0, 1.0), after(0.2, 0.0)
    proposals = [
        ValidProposal(0, "Fill", "specialized", free),
        ValidProposal(0, "Fill", "specialized", free),
        ValidProposal(0, "Fill", "generic", free),
        ValidProposal(0, "Fill", "generic", blocked),  # Fill(s1) fails in the simulator
        ValidProposal(0, "Fill", "base", s0_undone),  # Fill(s1) passes, the goal does not
        ValidProposal(1, "Fill", "base", free),  # the last step: no next step to probe
        ValidProposal(2, "Fill", "base", free),  # no such planning call: ignored
    ]
    stats: dict[str, ControllerStats] = {"Fill": ControllerStats()}
    probe = NextStepProbe(3, np.random.default_rng([0, 41]))
    spent = probe.follow(planner, UniformSampler(), task, result, proposals, stats)
    assert dict(stats["Fill"].next_step_feasible) == {
        "specialized": [True, True],
        "generic": [True, False],
        "base": [False],
    }
    # A feasible next step stops at its first draw; an infeasible one spends all 3.
    assert spent == 3 * 1 + 2 * 3
    # The probe drew from its own generator only: 9 uniform draws.
    expected = np.random.default_rng([0, 41])
    expected.uniform(size=9)
    assert probe.rng.uniform() == pytest.approx(expected.uniform())

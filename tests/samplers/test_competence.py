"""The competence weighting: exact posteriors, floors, the outcome channel, the ledger."""

import numpy as np
import pytest

from tamp_ll.core.interfaces import SampleOutcome, Sampler
from tamp_ll.planning import PlannerConfig, SeSamEPlanner
from tamp_ll.samplers.competence import CompetenceWeighting, EvidenceLedger, entry_key
from tamp_ll.samplers.mixture import MixtureSampler
from tests.helpers.toy_domain import InOrderPlanner, ToyDomain
from tests.samplers.test_samplers import FixedModel, fixed_bank, toy_call

BASE = entry_key("toy", "Fill[slot]", "uniform", "")
SPEC = entry_key("toy", "Fill[slot]", "specialized", "specialized:Fill[slot]")
GEN = entry_key("toy", "Fill[slot]", "generic", "generic:Fill")


def test_hand_made_outcomes_give_exact_beta_parameters():
    w = CompetenceWeighting(outcome="pass", prior=(1.0, 2.0))
    w.observe(SPEC, True)
    w.observe(SPEC, False)
    w.observe(BASE, True, cost=3)  # 3 samples: 1 pass, 2 internal tries failed
    w.observe(SPEC, True)
    w.observe_plan([0, 3])  # calls 0 and 3 make the returned plan
    assert w.problem == {SPEC: [2, 1, 2, 1, 0, 1], BASE: [1, 2, 0, 3, 0, 0]}
    assert w.beta(SPEC) == (3.0, 3.0) and w.beta(BASE) == (2.0, 4.0)
    assert w.beta(GEN) == (1.0, 2.0)  # no evidence: the prior
    w.outcome = "plan"
    assert w.beta(SPEC) == (3.0, 3.0) and w.beta(BASE) == (1.0, 5.0)
    w.outcome = "mix"
    assert w.beta(BASE) == (1.5, 4.5)
    w.reset()  # no ledger: the problem's evidence carries over to the next problem
    assert w.problem == {} and w.posterior == {SPEC: [2, 1, 2, 1, 0, 1], BASE: [1, 2, 0, 3, 0, 0]}
    w.observe(SPEC, False)
    # mix: posterior [2, 1, 2, 1] plus this problem's [0, 1, 0, 0], half of pass and plan
    assert w.beta(SPEC) == (1.0 + 0.5 * (2 + 2), 2.0 + 0.5 * (2 + 1))
    # A ledger state: planned from its posterior, nothing carried over between problems;
    # a row saved before the next-step outcome is padded.
    w.load_state({"posterior": {GEN: [4, 0, 1, 3]}, "carry_over": False})
    w.observe(GEN, True)
    w.reset()
    assert w.posterior == {GEN: [4, 0, 1, 3, 0, 0]}


def test_plan_cost_at_end_defers_the_internal_tries_to_the_plan_credit():
    w = CompetenceWeighting(outcome="plan", plan_cost_at="end")
    w.observe(BASE, True, cost=4)  # 1 pass, 3 internal tries
    w.observe(SPEC, True)
    # Pass evidence counts at once; the plan outcome waits for the problem's end.
    assert w.problem == {BASE: [1, 3, 0, 0, 0, 0], SPEC: [1, 0, 0, 0, 0, 0]}
    assert w.beta(BASE) == (1.0, 1.0) == w.beta(SPEC)
    w.observe_plan([0])
    assert w.problem == {BASE: [1, 3, 1, 3, 0, 0], SPEC: [1, 0, 0, 1, 0, 0]}
    at_call = CompetenceWeighting(outcome="plan")
    at_call.observe(BASE, True, cost=4)
    assert at_call.beta(BASE) == (1.0, 4.0)  # the seed behaviour: at the call
    at_call.observe(SPEC, True)
    at_call.observe_plan([0])
    assert at_call.problem == w.problem  # the same evidence once the problem ends
    with pytest.raises(ValueError, match="unknown sampler.weighting.plan_cost_at 'later'"):
        CompetenceWeighting(plan_cost_at="later")


def test_the_next_step_outcome_is_decided_at_once_for_a_failed_call_later_for_a_pass():
    w = CompetenceWeighting(outcome="next")
    w.observe(BASE, True, cost=3)  # passes; its 2 internal tries wait for the decision
    w.observe(SPEC, False)  # a failed call made no state: a next-step failure at once
    w.observe(SPEC, True)
    # (the tries count against the plan outcome at the call: plan_cost_at=call)
    assert w.problem == {BASE: [1, 2, 0, 2, 0, 0], SPEC: [1, 1, 0, 0, 0, 1]}
    w.observe_next(0, True)  # the base's state let the next step pass: 1 success, 2 tries
    w.observe_next(2, False)  # the specialized call's state was a dead end
    assert w.problem == {BASE: [1, 2, 0, 2, 1, 2], SPEC: [1, 1, 0, 0, 0, 2]}
    assert w.beta(BASE) == (2.0, 3.0) and w.beta(SPEC) == (1.0, 3.0)
    w.observe_plan([0])  # the plan credit is kept apart
    assert w.problem[BASE][2:4] == [1, 2] and w.problem[SPEC][2:4] == [0, 2]


def test_the_ledger_merges_in_index_order_and_applies_the_update_rule():
    ledger = EvidenceLedger(merge_every=2, at_update="decay", decay=0.5)
    assert ledger.chunks([3, 4, 5, 6, 7, 8]) == [[3], [4, 5], [6, 7], [8]]
    ledger.add(0, {SPEC: [1, 1, 0, 2, 0, 0]})
    assert ledger.planning_state()["posterior"] == {}  # the chunk [0, 1] is not over
    ledger.add(1, {SPEC: [2, 0, 2, 0, 0, 0], BASE: [0, 4, 0, 4, 0, 0]})
    assert ledger.planning_state() == {
        "posterior": {SPEC: [3, 1, 2, 2, 0, 0], BASE: [0, 4, 0, 4, 0, 0]},
        "carry_over": False,
    }
    ledger.add(2, {GEN: [1, 0, 1, 0, 0, 0]})
    ledger.at_update(["specialized:Fill[slot]", "generic:Other"])  # the base is never touched
    assert ledger.merged == {
        SPEC: [1.5, 0.5, 1, 1, 0, 0],
        BASE: [0, 4, 0, 4, 0, 0],
        GEN: [1, 0, 1, 0, 0, 0],
    }
    assert ledger.chunk_start == ledger.merged  # an update starts a chunk
    restored = EvidenceLedger(2, "reset", state=ledger.state())
    restored.at_update(["generic:Fill"])
    assert restored.merged[GEN] == [0, 0, 0, 0, 0, 0]
    assert restored.merged[SPEC] == [1.5, 0.5, 1, 1, 0, 0]


def drive(rule: str, failing: str, posterior=None, calls: int = 200) -> np.ndarray:
    """Calls at one state whose outcome passes unless `failing` drew; its share per call."""
    domain, state, op = toy_call()
    weighting = CompetenceWeighting(rule=rule)
    bank = fixed_bank(specialized=FixedModel(0.9, 0.0), generic=FixedModel(0.9, 0.0))
    sampler = MixtureSampler(domain, weighting=weighting, bank=bank)
    if posterior:
        weighting.load_state({"posterior": posterior})
    rng = np.random.default_rng(0)
    sampler.reset()
    shares = []
    for _ in range(calls):
        _, source, cost = sampler.sample_with_cost(state, op, rng)
        sampler.observe(SampleOutcome(op, source, source != failing, cost))
        assert sum(sampler.last_weights.values()) == pytest.approx(1.0)
        shares.append(sampler.last_weights[failing])
    return np.array(shares)


@pytest.mark.parametrize("rule, within", [("ucb", 2), ("thompson", 3)])
def test_a_component_that_always_fails_falls_to_the_floor(rule, within):
    # The generic model used to work (5 passes, e.g. before a model update); now it fails.
    shares = drive(rule, "generic", {GEN: [5.0, 0.0, 0.0, 0.0]})
    assert shares[0] == pytest.approx(0.9)  # first the best: 1 - base floor 0.05 - 0.05
    assert np.all(shares[within:] == pytest.approx(0.05))  # then the floor, for good
    assert shares[within - 1] > 0.05


@pytest.mark.parametrize("rule, within", [("ucb", 1), ("thompson", 2)])
def test_a_base_that_always_fails_falls_to_its_floor(rule, within):
    shares = drive(rule, "uniform")
    assert shares[:within].max() >= 0.2  # the base floor (0.2) while nothing beats the base
    assert np.all(shares[within:] == pytest.approx(0.05))  # beaten: the common floor


def test_a_type_without_a_specialized_model_gets_no_fixed_half():
    domain, state, op = toy_call()
    weighting = CompetenceWeighting(rule="ucb")
    sampler = MixtureSampler(
        domain, weighting=weighting, bank=fixed_bank(generic=FixedModel(0.9, 0))
    )
    rng = np.random.default_rng(0)
    sampler.sample_with_cost(state, op, rng)
    assert sampler.last_weights == pytest.approx({"uniform": 0.95, "generic": 0.05})  # a tie
    for _ in range(5):
        _, source, _ = sampler.sample_with_cost(state, op, rng)
        sampler.observe(SampleOutcome(op, source, source == "generic"))
    assert sampler.last_weights["generic"] == pytest.approx(0.95)


class CostlyRecorder(Sampler):
    """Proposes 0.6 (passes) at 3 samples a call; records what the planner reports."""

    def __init__(self) -> None:
        self.outcomes, self.plans = [], []

    def sample(self, state, ground_op, rng):
        return np.array([0.6]), "costly"

    def sample_with_cost(self, state, ground_op, rng, max_cost=None):
        return np.array([0.6]), "costly", 3

    def observe(self, outcome):
        self.outcomes.append(outcome)

    def observe_plan(self, plan_calls):
        self.plans.append(list(plan_calls))


def test_outcomes_are_reported_only_for_counted_calls():
    domain = ToyDomain(2)
    task = domain.sample_task(np.random.default_rng(0))
    recorder = CostlyRecorder()
    planner = SeSamEPlanner(
        domain, PlannerConfig(max_samples_total=5, max_samples_per_step=2),
        backend=InOrderPlanner(2),
    )  # fmt: skip
    result = planner.solve(task, recorder, np.random.default_rng(0))
    # The first call is counted (3 of B = 5); the second would cross B: not simulated, no
    # outcome (its 3 tries are drawn all the same).
    assert not result.solved and len(result.attempts) == 1
    assert (result.num_samples, result.num_samples_drawn) == (5, 6)
    first_op = result.attempts[0].ground_op
    assert recorder.outcomes == [SampleOutcome(first_op, "costly", True, 3)]
    assert recorder.plans == [[]]
    recorder = CostlyRecorder()
    planner = SeSamEPlanner(domain, PlannerConfig(max_samples_total=6, max_samples_per_step=2),
                            backend=InOrderPlanner(2))  # fmt: skip
    result = planner.solve(task, recorder, np.random.default_rng(0))
    assert result.solved and [o.passed for o in recorder.outcomes] == [True, True]
    assert recorder.plans == [result.plan_attempts] == [[0, 1]]


def next_step_passed(attempts, position: int) -> bool:
    """Whether a call passed and the next step then passed from its state (or it was the
    last step), read off the call sequence of a solved problem: the calls after it at the
    next step, up to the next call at its own step or before."""
    attempt = attempts[position]
    if not attempt.valid:
        return False
    last_step = max(a.step for a in attempts)
    if attempt.step == last_step:
        return True
    for later in attempts[position + 1 :]:
        if later.step <= attempt.step:
            return False
        if later.step == attempt.step + 1 and later.valid:
            return True
    raise AssertionError("a solved problem decides every passing call")


def test_the_mixture_learns_exactly_what_the_planner_reports():
    domain = ToyDomain(2)
    bank = fixed_bank(specialized=FixedModel(0.9, 0.0), generic=FixedModel(0.1, 0.0))
    weighting = CompetenceWeighting()
    sampler = MixtureSampler(domain, weighting=weighting, bank=bank)
    planner = SeSamEPlanner(
        domain, PlannerConfig(max_samples_per_step=5), backend=InOrderPlanner(2)
    )
    expected: dict[str, list[float]] = {}
    names = {"uniform": BASE, "specialized": SPEC, "generic": GEN}
    for i in range(4):
        result = planner.solve(
            domain.sample_task(np.random.default_rng(i)), sampler, np.random.default_rng(i)
        )
        for position, attempt in enumerate(result.attempts):
            row = expected.setdefault(names[attempt.source], [0, 0, 0, 0, 0, 0])
            row[0 if attempt.valid else 1] += 1
            row[2 if position in result.plan_attempts else 3] += 1
            row[4 if next_step_passed(result.attempts, position) else 5] += 1
        assert result.solved
    sampler.reset()  # carries the last problem over
    assert weighting.posterior == expected
    assert expected[GEN][0] == 0 and expected[SPEC][1] == 0  # generic 0.1 fails, spec passes


def test_combined_with_geometric_the_mass_above_the_floors_follows_rate_times_weight():
    domain, state, op = toy_call()
    weighting = CompetenceWeighting(rule="ucb", combine_geometric=True)
    bank = fixed_bank(specialized=FixedModel(0.9, 0.01), generic=FixedModel(0.9, 1.0))
    sampler = MixtureSampler(domain, weighting=weighting, bank=bank)
    sampler.sample_with_cost(state, op, np.random.default_rng(0))
    # Equal rates (no evidence): the geometric weights 1/1 : 1/0.01 : 1/1 split the 0.7 left.
    inverse = np.array([1 / (1 + 1e-6), 1 / (0.01 + 1e-6), 1 / (1 + 1e-6)])
    expected = np.array([0.2, 0.05, 0.05]) + 0.7 * inverse / inverse.sum()
    assert list(sampler.last_weights.values()) == pytest.approx(expected.tolist())
    assert weighting.needs_norm and not CompetenceWeighting().needs_norm

"""The learned samplers' proposal pre-check (`sampler.proposal_precheck`): redraws, cost, B."""

import numpy as np
import pytest

from tamp_ll.config.loading import ConfigError, load_domain, load_option
from tamp_ll.core.interfaces import PROPOSAL_TRIES, SampleOutcome
from tamp_ll.experiments.common import build_sampler
from tamp_ll.learning.records import records_from_result
from tamp_ll.models.bank import ModelBank
from tamp_ll.planning import PlannerConfig, SeSamEPlanner
from tamp_ll.samplers.base import precheck_enabled
from tamp_ll.samplers.competence import CompetenceWeighting
from tamp_ll.samplers.learned import DiffusionSampler, NSRTSampler
from tamp_ll.samplers.mixture import MixtureSampler
from tamp_ll.samplers.weighting import UniformWeighting
from tests.helpers.toy_bank import SMALL_MODEL
from tests.helpers.toy_domain import InOrderPlanner, ToyDomain
from tests.samplers.scripted import ScriptedModel


class RejectingToy(ToyDomain):
    """The toy domain with a pre-check: params below 0.5 (those that fail) are rejected."""

    def __init__(self, num_slots: int = 1) -> None:
        super().__init__(num_slots)
        self.checked: list[float] = []

    def proposal_rejected(self, state, ground_op, params) -> bool:
        self.checked.append(float(params[0]))
        return bool(params[0] < 0.5)


def bank_of(specialized=None, generic=None) -> ModelBank:
    bank = ModelBank(SMALL_MODEL, aux_norm={"Fill": [1.0]})
    if specialized is not None:
        bank.put("specialized", "Fill[slot]", specialized)
    if generic is not None:
        bank.put("generic", "Fill", generic)
    return bank


def first_call(domain):
    state = domain.sample_task(np.random.default_rng(0)).init
    return state, domain.operators[0].ground([domain.slots[0]])


def specialized_sampler(domain, script, precheck=True) -> DiffusionSampler:
    bank = bank_of(specialized=ScriptedModel(script))
    return DiffusionSampler(
        domain, "specialized", bank=bank, candidate_batch_size=1, proposal_precheck=precheck
    )


def test_rejected_draws_are_redrawn_and_each_one_is_a_sample():
    domain = RejectingToy()
    state, op = first_call(domain)
    sampler = specialized_sampler(domain, [0.1, 0.2, 0.3, 0.7])
    params, source, cost = sampler.sample_with_cost(state, op, np.random.default_rng(0))
    # Three rejected draws and the accepted one: cost 4, as the hand-crafted tries count.
    assert (params[0], source, cost) == (0.7, "specialized", 4)
    assert domain.checked == [0.1, 0.2, 0.3, 0.7]
    assert sampler.precheck_draws == {"Fill": 4} and sampler.precheck_rejections == {"Fill": 3}
    described = sampler.describe()  # what experiment=solve's summary.json carries
    assert described["proposal_precheck"] is True
    assert (described["precheck_draws"], described["precheck_rejections"]) == (
        {"Fill": 4},
        {"Fill": 3},
    )


def test_the_tries_stop_at_max_cost_and_at_the_shared_cap():
    domain = RejectingToy()
    state, op = first_call(domain)
    capped = specialized_sampler(domain, [0.1, 0.2, 0.3, 0.7])
    params, _, cost = capped.sample_with_cost(state, op, np.random.default_rng(0), max_cost=2)
    assert (params[0], cost) == (0.2, 2)  # what is left of B: the last (rejected) draw returns
    assert domain.checked == [0.1, 0.2]
    hopeless = specialized_sampler(domain, [0.1])
    for max_cost, expected in ((None, PROPOSAL_TRIES), (10_000, PROPOSAL_TRIES), (1, 1)):
        _, _, cost = hopeless.sample_with_cost(state, op, np.random.default_rng(0), max_cost)
        assert cost == expected
    assert PROPOSAL_TRIES == 50


def test_off_and_auto_under_operator_features_leave_the_call_alone():
    domain = RejectingToy()
    state, op = first_call(domain)
    for setting in (False, "auto", "false"):
        sampler = specialized_sampler(domain, [0.1, 0.7], precheck=setting)
        assert not sampler.proposal_precheck
        params, _, cost = sampler.sample_with_cost(state, op, np.random.default_rng(0))
        assert (params[0], cost) == (0.1, 1)
        assert "precheck_draws" not in sampler.describe()
    assert domain.checked == []
    assert precheck_enabled("auto", load_domain("books", features="scene"))
    assert not precheck_enabled("auto", load_domain("books"))
    assert precheck_enabled("TRUE", domain) and precheck_enabled(True, domain)
    with pytest.raises(ValueError, match="must be auto, true or false, got 'maybe'"):
        precheck_enabled("maybe", domain)


def test_a_bad_setting_is_one_config_error():
    node = load_option("sampler", "mixture")
    node["proposal_precheck"] = "maybe"
    with pytest.raises(ConfigError) as info:
        build_sampler(node, ToyDomain(1))
    assert "\n" not in str(info.value)
    assert "sampler.proposal_precheck must be auto, true or false, got 'maybe'" in str(info.value)


class Recording(DiffusionSampler):
    """Records the outcomes the planner reports."""

    outcomes: list

    def observe(self, outcome):
        self.outcomes.append(outcome)


def test_the_planner_charges_every_draw_to_b_and_sees_only_the_accepted_ones():
    domain = RejectingToy(num_slots=2)
    task = domain.sample_task(np.random.default_rng(0))
    bank = bank_of(specialized=ScriptedModel([0.1, 0.2, 0.7, 0.3, 0.8]))
    sampler = Recording(domain, "specialized", bank=bank, candidate_batch_size=1,
                        proposal_precheck=True)  # fmt: skip
    sampler.outcomes = []
    planner = SeSamEPlanner(
        domain, PlannerConfig(max_samples_per_step=5), backend=InOrderPlanner(2)
    )
    result = planner.solve(task, sampler, np.random.default_rng(0))
    # Slot 0: 0.1, 0.2 rejected, 0.7 accepted (3 samples); slot 1: 0.3 rejected, 0.8 (2).
    assert result.solved and result.num_samples == 5 and result.num_samples_drawn == 5
    assert [a.cost for a in result.attempts] == [3, 2]
    assert [float(a.params[0]) for a in result.attempts] == [0.7, 0.8]
    assert result.source_counts == {"specialized": 5}
    ops = [a.ground_op for a in result.attempts]
    assert sampler.outcomes == [
        SampleOutcome(ops[0], "specialized", True, 3),
        SampleOutcome(ops[1], "specialized", True, 2),
    ]
    records = records_from_result(domain, task, result, problem=0)
    assert sorted(float(r.phi[0]) for r in records) == [0.7, 0.8]  # no rejected draw


def test_b_ends_the_search_as_the_hand_crafted_tries_do():
    domain = RejectingToy(num_slots=1)
    task = domain.sample_task(np.random.default_rng(0))
    sampler = specialized_sampler(domain, [0.1, 0.2, 0.3, 0.4, 0.7])
    planner = SeSamEPlanner(
        domain, PlannerConfig(max_samples_total=3, max_samples_per_step=3),
        backend=InOrderPlanner(1),
    )  # fmt: skip
    result = planner.solve(task, sampler, np.random.default_rng(0))
    # The call may spend 3 = B: three rejected draws, the last (0.3) simulated and failing.
    assert not result.solved and result.num_samples == 3
    assert [(float(a.params[0]), a.cost, a.valid) for a in result.attempts] == [(0.3, 3, False)]


def test_the_mixture_redraws_from_the_component_it_chose():
    domain = RejectingToy()
    state, op = first_call(domain)
    specialized = ScriptedModel([0.1, 0.2, 0.7])  # aux error 0: weight about 1
    generic = ScriptedModel([0.05], aux_offset=1.0)
    sampler = MixtureSampler(
        domain, bank=bank_of(specialized, generic), candidate_batch_size=1,
        proposal_precheck=True,
    )  # fmt: skip
    params, source, cost = sampler.sample_with_cost(state, op, np.random.default_rng(0))
    assert (params[0], source, cost) == (0.7, "specialized", 3)
    assert sampler.last_weights["specialized"] > 0.999
    assert specialized.calls == 3 and generic.calls == 1  # only the chosen one redraws
    assert domain.checked == [0.1, 0.2, 0.7]


def test_the_competence_mixture_and_nsrt_are_prechecked_too():
    domain = RejectingToy()
    state, op = first_call(domain)
    sampler = MixtureSampler(
        domain, weighting=CompetenceWeighting(), bank=bank_of(ScriptedModel([0.1, 0.7])),
        candidate_batch_size=1, proposal_precheck=True,
    )  # fmt: skip
    rng = np.random.default_rng(0)
    calls = [sampler.sample_with_cost(state, op, rng) for _ in range(40)]
    learned = [c for c in calls if c[1] == "specialized"]
    assert learned and all(c[0][0] == 0.7 and c[2] == 2 for c in learned)
    assert all(c[2] == 1 for c in calls if c[1] == "uniform")
    assert sampler.precheck_rejections == {"Fill": len(learned)}

    class Proposer:
        """Stands in for an NSRT model: 0.2, then 0.9."""

        def __init__(self) -> None:
            self.values = iter([0.2, 0.9])

        def sample(self, x, rng):
            return np.array([next(self.values)]), 1

    bank = ModelBank(SMALL_MODEL)
    bank.put("nsrt", "Fill[slot]", Proposer())
    nsrt = NSRTSampler(domain, bank=bank, proposal_precheck=True)
    params, source, cost = nsrt.sample_with_cost(state, op, np.random.default_rng(0))
    assert (params[0], source, cost) == (0.9, "nsrt", 2)


class BoxModel:
    """Uniform candidates in a controller's box, from the pass's generator."""

    def __init__(self, controller) -> None:
        self.low, self.high = controller.low_array, controller.high_array

    def draw_candidates(self, x, num, generator):
        import torch

        unit = torch.rand((num, len(self.low)), generator=generator, dtype=torch.float64)
        params = self.low + unit.numpy() * (self.high - self.low)
        return params, params


class EveryKeyBank(ModelBank):
    """A bank with a box model for every key of both tables."""

    def __init__(self, controllers) -> None:
        super().__init__(SMALL_MODEL)
        self.by_name = {c.name: BoxModel(c) for c in controllers}

    def get(self, kind, key):
        return self.by_name[key.split("[", 1)[0]] if kind in ("specialized", "generic") else None


def test_on_a_planar_domain_the_precheck_changes_nothing():
    domain = load_domain("books")
    planner = SeSamEPlanner(domain, PlannerConfig(max_samples_total=300))
    runs = {}
    for setting in (False, True):
        bank = EveryKeyBank(domain.controllers)
        sampler = MixtureSampler(
            domain, weighting=UniformWeighting(), bank=bank, candidate_batch_size=4,
            proposal_precheck=setting,
        )  # fmt: skip
        results = []
        for index in range(2):
            task = domain.sample_task(np.random.default_rng([0, 0, index, 0]))
            results.append(planner.solve(task, sampler, np.random.default_rng([0, 0, index, 1])))
        runs[setting] = (sampler, results)
    (_, off), (checked, on) = runs[False], runs[True]
    for a, b in zip(off, on, strict=True):
        assert (a.solved, a.num_samples, a.num_samples_drawn) == (
            b.solved, b.num_samples, b.num_samples_drawn,
        )  # fmt: skip
        assert a.source_counts == b.source_counts
        assert all(
            np.array_equal(x.params, y.params) for x, y in zip(a.attempts, b.attempts, strict=True)
        )
    learned = sum(n for r in on for s, n in r.source_counts.items() if s != "uniform")
    assert learned > 0 and sum(checked.precheck_draws.values()) == learned
    assert sum(checked.precheck_rejections.values()) == 0

"""The one cost rule (samplers/base.py, docs/architecture.md "What counts as a sample").

Params simulated or tested against the world are a sample; params only scored (a network's
score, the aux head's error against the analytic aux signals, the controller's box) are not.
Each test logs what the toy world saw and checks the planner's counts against it exactly.
"""

import numpy as np
import torch

from tamp_ll.config.loading import load_option
from tamp_ll.experiments.common import build_sampler
from tamp_ll.models.bank import ModelBank
from tamp_ll.models.nsrt import NSRTModel
from tamp_ll.planning import PlannerConfig, SeSamEPlanner
from tamp_ll.samplers.handcrafted import HandcraftedSampler
from tamp_ll.samplers.learned import DiffusionSampler, NSRTSampler
from tamp_ll.samplers.mixture import MixtureSampler
from tests.helpers.toy_bank import SMALL_MODEL
from tests.helpers.toy_domain import InOrderPlanner, ScriptedSampler, ToyDomain
from tests.samplers.scripted import ScriptedModel

PASS = 0.9


class WorldLog(ToyDomain):
    """The toy domain logging what touches its world: the params its pre-check tests
    (`tested`; rejected below `reject_below`), those it simulates (`simulated`) and those
    whose aux signals are computed for scoring (`scored`)."""

    def __init__(self, num_slots=1, blocked=(), reject_below=None) -> None:
        super().__init__(num_slots, blocked)
        self.reject_below = reject_below
        self.tested: list[float] = []
        self.simulated: list[float] = []
        self.scored: list[float] = []

    def proposal_rejected(self, state, ground_op, params) -> bool:
        self.tested.append(float(params[0]))
        return self.reject_below is not None and bool(params[0] < self.reject_below)

    def step(self, state, ground_op, params):
        self.simulated.append(float(params[0]))
        return super().step(state, ground_op, params)

    def aux_signals(self, state, ground_op, params):
        self.scored.append(float(params[0]))
        return super().aux_signals(state, ground_op, params)


def solve(domain, sampler, budget, per_step):
    planner = SeSamEPlanner(
        domain,
        PlannerConfig(max_samples_total=budget, max_samples_per_step=per_step),
        backend=InOrderPlanner(len(domain.slots)),
    )
    task = domain.sample_task(np.random.default_rng(0))
    return planner.solve(task, sampler, np.random.default_rng(0))


def bank_with(**models) -> ModelBank:
    bank = ModelBank(SMALL_MODEL, aux_norm={"Fill": [1.0]})
    for kind, model in models.items():
        bank.put(kind, "Fill[slot]" if kind != "generic" else "Fill", model)
    return bank


# ----- NSRT: the classifier's rejections are network scores, not samples ----------------------
class RecordingNSRT(NSRTModel):
    """A real NSRT model that records the proposals each draw went through."""

    def sample(self, x, rng):
        params, tries = super().sample(x, rng)
        self.tries.append(tries)
        return params, tries


def nsrt_model(classifier_logit: float) -> RecordingNSRT:
    """Regressor N(0, 1) in unit space (about a third of proposals outside the box); the
    classifier's logit is fixed: +100 accepts every in-box proposal, -100 rejects all."""
    torch.manual_seed(0)
    model = RecordingNSRT(2, 1, [0.0], [1.0], {"hidden_dim": 8, "max_rejection_tries": 20})
    with torch.no_grad():
        for layer in (model.regressor.net[-1], model.classifier.net[-1]):
            layer.weight.zero_()
            layer.bias.zero_()
        model.classifier.net[-1].bias.fill_(classifier_logit)
    model.has_classifier.fill_(True)
    model.is_fitted.fill_(True)
    model.tries = []
    return model.eval()


def test_nsrt_classifier_rejections_are_not_samples():
    for logit in (-100.0, 100.0):
        model = nsrt_model(logit)
        domain = WorldLog(1, blocked=[0])  # every simulated step fails: the search runs to B
        sampler = NSRTSampler(domain, bank=bank_with(nsrt=model))
        result = solve(domain, sampler, budget=7, per_step=3)
        assert not result.solved and result.failure_reason == "budget"
        # 7 calls, 7 simulated params, nothing pre-checked: 7 samples ...
        assert result.num_samples == result.num_samples_drawn == len(result.attempts) == 7
        assert [a.cost for a in result.attempts] == [1] * 7
        assert len(domain.simulated) == 7 and domain.tested == []
        assert result.source_counts == {"nsrt": 7}
        # ... however many proposals the box and the classifier turned down.
        assert len(model.tries) == 7
        if logit < 0:  # every in-box proposal rejected: 20 scored per call, 140 in all
            assert model.tries == [20] * 7
        else:  # the first in-box proposal is accepted; out-of-box ones are skipped
            assert sum(model.tries) > 7


# ----- best_of_5: the four unused candidates are only scored ---------------------------------
class BatchModel:
    """Stands in for a diffusion model: hands out scripted batches of (params, aux miss)."""

    def __init__(self, batches) -> None:
        self.batches, self.calls = batches, 0

    def draw_candidates(self, x, num, generator):
        params, misses = self.batches[self.calls % len(self.batches)]
        self.calls += 1
        assert num == len(params)
        column = np.array(params, dtype=float)[:, None]
        return column, column + np.array(misses, dtype=float)[:, None]


# Each call's 5 candidates; the one with miss 0 (aux error 0) is the best and stands for the
# component. The unused ones mostly pass (>= 0.5): simulated, they would have solved sooner.
BATCHES = [
    ([0.9, 0.8, 0.3, 0.7, 0.6], [0.4, 0.3, 0.0, 0.2, 0.1]),
    ([0.9, 0.4, 0.8, 0.7, 0.6], [0.4, 0.0, 0.3, 0.2, 0.1]),
    ([0.9, 0.8, 0.7, 0.6, 0.95], [0.4, 0.3, 0.0, 0.2, 0.1]),
]


def best_of_5(domain, precheck):
    """`sampler=mixture sampler/weighting=best_of_5` as the config builds it."""
    node = load_option("sampler", "mixture", ["sampler/weighting=best_of_5"])
    node["candidate_batch_size"] = 5
    node["proposal_precheck"] = precheck
    specialized = BatchModel(BATCHES)
    generic = BatchModel([([0.5] * 5, [1.0] * 5)])  # error 1, as the base's sqrt(D)
    bank = bank_with(specialized=specialized, generic=generic)
    sampler = build_sampler(node, domain, bank=bank)
    assert sampler.weighting.candidates_per_component == 5
    return sampler, specialized, generic


def test_best_of_5_costs_one_sample_per_tested_candidate():
    for precheck in (False, True):
        domain = WorldLog(1)
        sampler, specialized, generic = best_of_5(domain, precheck)
        result = solve(domain, sampler, budget=10, per_step=5)
        # The best candidates 0.3 and 0.4 fail, 0.7 passes: three calls, three samples.
        assert result.solved and result.num_samples == result.num_samples_drawn == 3
        assert [a.cost for a in result.attempts] == [1, 1, 1]
        assert result.source_counts == {"specialized": 3}
        assert domain.simulated == [0.3, 0.4, 0.7]
        assert domain.tested == ([0.3, 0.4, 0.7] if precheck else [])
        # 5 candidates per component per call were drawn and scored, never tested.
        assert specialized.calls == generic.calls == 3
        assert len(domain.scored) == 3 * 2 * 5
    # A rejected best candidate is redrawn from its component: the redraw is tested too.
    domain = WorldLog(1, reject_below=0.5)
    sampler, _, _ = best_of_5(domain, True)
    result = solve(domain, sampler, budget=10, per_step=5)
    # 0.3 is rejected; the redraw, the next batch's first candidate (0.9), passes: cost 2.
    assert domain.tested == [0.3, 0.9] and domain.simulated == [0.9]
    assert result.solved and result.num_samples == result.num_samples_drawn == 2


# ----- a call that would cross B ----------------------------------------------------------
class Overspender(ScriptedSampler):
    """Reports 3 samples a call, whatever is left of B (it ignores `max_cost`)."""

    def sample_with_cost(self, state, ground_op, rng, max_cost=None):
        params, source = self.sample(state, ground_op, rng)
        return params, source, 3


class TriesTooMany(WorldLog):
    """A hand-crafted sampler that collision-tests 4 params a call, ignoring `max_tries`."""

    def handcrafted_draw(self, state, ground_op, rng, max_tries=None):
        for value in (0.1, 0.2, 0.3, PASS):
            self.tested.append(value)
        return np.array([PASS]), 4


def test_a_call_that_would_cross_b_is_drawn_but_charged_b():
    domain = WorldLog(2)
    result = solve(domain, Overspender({"s0": [PASS], "s1": [PASS]}), budget=5, per_step=5)
    # Call 1 spends 3 and is simulated; call 2 spends 3 with 2 left: not simulated, the
    # search ends. Charged B = 5; drawn 6; its source counts, it leaves no attempt.
    assert not result.solved and result.failure_reason == "budget"
    assert (result.num_samples, result.num_samples_drawn) == (5, 6)
    assert result.overrun == ("script_s1", 3)
    assert result.source_counts == {"script_s0": 3, "script_s1": 3}
    assert len(result.attempts) == 1 and domain.simulated == [PASS]
    # The same through the hand-crafted sampler: every collision test is drawn.
    domain = TriesTooMany(1, blocked=[0])
    result = solve(domain, HandcraftedSampler(domain), budget=6, per_step=5)
    assert (result.num_samples, result.num_samples_drawn) == (6, 8)
    assert result.num_samples_drawn == len(domain.tested) and len(domain.simulated) == 1
    assert result.source_counts == {"handcrafted": 8} and result.overrun == ("handcrafted", 4)
    # Within B nothing is overrun: drawn = charged = the costs of the attempts.
    within = solve(WorldLog(2), Overspender({"s0": [PASS], "s1": [PASS]}), 6, 5)
    assert within.solved and within.overrun is None
    assert within.num_samples == within.num_samples_drawn == 6


# ----- the proposal pre-check: every redraw is tested, so every redraw is a sample ---------------
class Proposer:
    """Stands in for an NSRT model: scripted proposals, each as if 7 had been scored."""

    def __init__(self, values) -> None:
        self.values = iter(values)

    def sample(self, x, rng):
        return np.array([next(self.values)]), 7


def test_precheck_redraws_are_samples_for_every_learned_method():
    script = [0.1, 0.2, 0.7, 0.3, 0.8]  # slot 0: 0.1, 0.2 rejected, 0.7; slot 1: 0.3, 0.8
    samplers = {
        "specialized": lambda d: DiffusionSampler(
            d, bank=bank_with(specialized=ScriptedModel(script)), candidate_batch_size=1,
            proposal_precheck=True,
        ),
        "nsrt": lambda d: NSRTSampler(
            d, bank=bank_with(nsrt=Proposer(script)), proposal_precheck=True
        ),
        "mixture": lambda d: MixtureSampler(
            d, bank=bank_with(specialized=ScriptedModel(script),
                              generic=ScriptedModel([0.05], aux_offset=1.0)),
            candidate_batch_size=1, proposal_precheck=True,
        ),
    }  # fmt: skip
    for name, make in samplers.items():
        domain = WorldLog(2, reject_below=0.5)
        result = solve(domain, make(domain), budget=100, per_step=5)
        assert result.solved and domain.tested == script and domain.simulated == [0.7, 0.8]
        assert [a.cost for a in result.attempts] == [3, 2], name
        assert result.num_samples == result.num_samples_drawn == len(domain.tested) == 5
        assert result.source_counts == {name if name != "mixture" else "specialized": 5}

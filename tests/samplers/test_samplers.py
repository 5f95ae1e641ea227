"""Sampler methods: weighting rules, the mixture's choices, fallbacks, the candidate cache."""

import math

import numpy as np
import pytest

from tamp_ll.models.bank import ModelBank
from tamp_ll.models.nsrt import NSRTModel
from tamp_ll.planning import PlannerConfig, SeSamEPlanner
from tamp_ll.samplers.base import CandidateCache, make_base_sampler
from tamp_ll.samplers.handcrafted import HandcraftedSampler
from tamp_ll.samplers.learned import DiffusionSampler, NSRTSampler
from tamp_ll.samplers.mixture import MixtureSampler
from tamp_ll.samplers.uniform import UniformSampler
from tamp_ll.samplers.weighting import (
    MIXTURE_EPS,
    Candidate,
    GeometricWeighting,
    MixtureCall,
    UniformWeighting,
    aux_error,
    inverse_error_weights,
    uniform_error,
)
from tests.helpers.toy_bank import SMALL_MODEL, toy_bank
from tests.helpers.toy_domain import InOrderPlanner, ToyDomain


class FixedModel:
    """Stands in for a diffusion model: a fixed proposal and a fixed aux-head offset."""

    def __init__(self, value: float, aux_offset: float) -> None:
        self.value, self.aux_offset, self.calls = value, aux_offset, 0

    def draw_candidates(self, x, num, generator):
        """The DiffusionModel interface: `num` (params, predicted aux) at state x."""
        self.calls += 1
        params = np.full((num, 1), self.value)
        return params, params + self.aux_offset  # the toy domain's aux signal is the param


def fixed_bank(specialized=None, generic=None) -> ModelBank:
    bank = ModelBank(SMALL_MODEL, aux_norm={"Fill": [1.0]})
    if specialized is not None:
        bank.put("specialized", "Fill[slot]", specialized)
    if generic is not None:
        bank.put("generic", "Fill", generic)
    return bank


def toy_call():
    domain = ToyDomain(2)
    state = domain.sample_task(np.random.default_rng(0)).init
    return domain, state, domain.operators[0].ground([domain.slots[0]])


def test_aux_error_and_uniform_error_formulas():
    assert aux_error([1.0, 2.0], [0.0, 0.0], np.array([1.0, 4.0])) == pytest.approx(math.sqrt(1.25))
    assert uniform_error(7) == pytest.approx(math.sqrt(7))


def test_inverse_error_weights_follow_the_formula():
    errors = {"uniform": uniform_error(4), "specialized": 0.5, "generic": 1.5}
    inverse = [1 / (e + MIXTURE_EPS) for e in errors.values()]
    weights = inverse_error_weights(errors)
    assert weights["uniform"] == pytest.approx((1 / (2.0 + MIXTURE_EPS)) / sum(inverse))
    assert weights["uniform"] == pytest.approx(0.5 / (2 + 2 / 3 + 0.5), rel=1e-5)
    assert inverse_error_weights({"a": 0.0, "b": 0.8})["a"] > 0.9999


def test_each_weighting_rule_on_fixed_candidates():
    domain, state, op = toy_call()
    candidates = {
        "specialized": Candidate(np.array([0.7]), np.array([0.7])),  # error 0
        "generic": Candidate(np.array([0.2]), np.array([0.6])),  # error 0.4 / 0.5 = 0.8
    }
    call = MixtureCall(domain, state, op, np.zeros(2), candidates, "uniform", np.array([0.5]))
    geometric = GeometricWeighting().weights(call)
    assert list(geometric) == ["uniform", "specialized", "generic"]
    expected = inverse_error_weights({"uniform": 1.0, "specialized": 0.0, "generic": 0.8})
    assert geometric == pytest.approx(expected)
    assert UniformWeighting().weights(call) == pytest.approx(
        {"uniform": 1 / 3, "specialized": 1 / 3, "generic": 1 / 3}
    )


def test_mixture_prefers_the_component_with_the_lower_aux_error():
    domain, state, op = toy_call()
    good, bad = FixedModel(0.9, 0.01), FixedModel(0.1, 1.0)
    sampler = MixtureSampler(domain, bank=fixed_bank(specialized=good, generic=bad))
    rng = np.random.default_rng(0)
    sources = [sampler.sample(state, op, rng)[1] for _ in range(3000)]
    share = {s: sources.count(s) / len(sources) for s in set(sources)}
    # weights 1/0.01 : 1/1 : 1/1 (base error sqrt(1)): the specialized share is 100/102
    assert share["specialized"] == pytest.approx(100 / 102, abs=0.01)
    assert sampler.last_weights["specialized"] == pytest.approx(100 / 102, rel=1e-4)
    swapped = MixtureSampler(domain, bank=fixed_bank(specialized=bad, generic=good))
    sources = [swapped.sample(state, op, rng)[1] for _ in range(1000)]
    assert sources.count("generic") > 0.95 * len(sources)


def test_unknown_type_uses_half_generic_half_base():
    domain, state, op = toy_call()
    sampler = MixtureSampler(domain, bank=fixed_bank(generic=FixedModel(0.5, 0.0)))
    rng = np.random.default_rng(0)
    sources = [sampler.sample(state, op, rng)[1] for _ in range(2000)]
    assert set(sources) == {"generic", "uniform"}
    assert abs(sources.count("generic") / len(sources) - 0.5) < 0.05  # sd 0.011
    base_only = MixtureSampler(domain, bank=fixed_bank())
    assert {base_only.sample(state, op, rng)[1] for _ in range(50)} == {"uniform"}


def test_single_model_samplers_fall_back_on_the_base_until_their_model_exists():
    domain, state, op = toy_call()
    rng = np.random.default_rng(0)
    empty = DiffusionSampler(domain, "specialized", bank=fixed_bank())
    assert {empty.sample(state, op, rng)[1] for _ in range(20)} == {"uniform"}
    trained = DiffusionSampler(domain, "specialized", bank=fixed_bank(FixedModel(0.3, 0.0)))
    params, source = trained.sample(state, op, rng)
    assert source == "specialized" and params[0] == pytest.approx(0.3)
    with pytest.raises(ValueError, match="unknown pooling"):
        DiffusionSampler(domain, "per_domain", bank=fixed_bank())


def test_candidate_cache_reuses_a_batch_within_a_state_and_resets_between_problems():
    domain, state, op = toy_call()
    model = FixedModel(0.8, 0.0)
    bank = fixed_bank(specialized=model)
    sampler = DiffusionSampler(domain, "specialized", bank=bank, candidate_batch_size=4)
    rng = np.random.default_rng(0)
    for _ in range(4):
        sampler.sample(state, op, rng)
    assert model.calls == 1  # four draws from one reverse pass of 4 candidates
    sampler.sample(state, op, rng)
    assert model.calls == 2  # the batch ran out
    other = state.with_updates({domain.slots[0]: np.array([0.3, 0.0])})
    sampler.sample(other, op, rng)
    assert model.calls == 3  # another state, another batch
    sampler.reset()  # what the planner calls before each problem
    assert len(sampler.cache) == 0
    sampler.sample(state, op, rng)
    assert model.calls == 4
    with pytest.raises(ValueError, match="positive"):
        CandidateCache(0)


def test_nsrt_rejects_what_the_classifier_dislikes_and_falls_back_when_all_are_rejected():
    rng = np.random.default_rng(0)
    n = 400
    x = np.zeros((n, 1))
    phi = rng.uniform(-1.0, 1.0, (n, 1))  # the regressor learns a wide Gaussian around 0
    good = phi[:, 0] > 0.0  # the classifier learns: only positive params succeed
    model = NSRTModel(1, 1, [-1.0], [1.0], {"hidden_dim": 32, "max_rejection_tries": 50})
    model.fit_ranges(x)
    from tamp_ll.learning.datamodules import RetrainDataModule

    regressor = RetrainDataModule(model.regressor_tensors(x, phi), None, 512, 0)
    classifier = RetrainDataModule(model.classifier_tensors(x, phi, good), None, 512, 1)
    model.fit(regressor, classifier, (200, 300), seed=0, pos_weight=1.0)
    draws = [model.sample(np.zeros(1), rng) for _ in range(300)]
    accepted = np.array([d[0][0] for d in draws])
    assert (accepted > 0.0).mean() > 0.9  # regressor proposals: about half are positive
    assert np.mean([d[1] for d in draws]) > 1.3  # rejections cost extra proposals
    # A classifier that rejects everything: the in-box proposal it likes best comes back.
    with __import__("torch").no_grad():
        model.classifier.net[-1].bias.fill_(-100.0)
    params, tries = model.sample(np.zeros(1), rng)
    assert tries == 50 and -1.0 <= params[0] <= 1.0


def score_all_reference(model: NSRTModel, x: np.ndarray, rng: np.random.Generator):
    """The rejection step as first written: every proposal scored in one batch."""
    import torch

    from tamp_ll.models.scaling import as_tensor

    with torch.no_grad():
        xs = model.scale_x(x)
        mean, log_var = model.regressor(xs)
        mean, std = mean[0].double().numpy(), (0.5 * log_var[0]).exp().double().numpy()
        tries = model.config.max_rejection_tries
        proposals = mean + std * rng.standard_normal((tries, len(mean)))
        in_box = np.all(np.abs(proposals) <= 1.0, axis=1)
        inputs = torch.cat([xs.expand(tries, -1), as_tensor(proposals)], dim=1)
        scores = torch.sigmoid(model.classifier(inputs)).double().numpy()
    accepted = in_box & (scores >= 0.5)
    if accepted.any():
        return model.to_box(proposals[int(np.argmax(accepted))]), int(np.argmax(accepted)) + 1
    if in_box.any():
        return model.to_box(proposals[np.where(in_box, scores, -1.0).argmax()]), tries
    return model.to_box(np.clip(mean, -1.0, 1.0)), tries


@pytest.mark.parametrize("classifier_bias", [3.0, 0.0, -0.3, -100.0])
def test_nsrt_scoring_in_chunks_chooses_what_scoring_every_proposal_chooses(classifier_bias):
    import torch

    torch.manual_seed(0)
    model = NSRTModel(3, 2, [-2.0, 0.0], [2.0, 1.0], {"hidden_dim": 16})
    model.has_classifier.fill_(True)
    with torch.no_grad():
        model.classifier.net[-1].bias.fill_(classifier_bias)
        model.regressor.net[-1].weight.mul_(0.2)  # about half the proposals in the box
    model.eval()
    xs = np.random.default_rng(1).uniform(-1.0, 1.0, (200, 3))
    ours, theirs = np.random.default_rng(2), np.random.default_rng(2)
    drawn = []
    for x in np.repeat(xs, 2, axis=0):  # each x twice: the second call reuses the regression
        params, tries = model.sample(x, ours)
        expected, expected_tries = score_all_reference(model, x, theirs)
        assert tries == expected_tries
        np.testing.assert_array_equal(params, expected)
        drawn.append(tries)
    # The cases the chunks must get right all occur: first chunk, later chunk, none accepted.
    if classifier_bias == 0.0:
        assert min(drawn) == 1 and max(drawn) > 8


def test_nsrt_regression_is_recomputed_when_the_weights_change():
    import torch

    model = NSRTModel(2, 1, [-1.0], [1.0], {"hidden_dim": 8})
    model.eval()
    x = np.array([0.3, -0.2])
    before = model.sample(x, np.random.default_rng(0))[0]
    with torch.no_grad():
        for param in model.regressor.parameters():
            param.add_(0.5)
    after = model.sample(x, np.random.default_rng(0))[0]
    assert not np.array_equal(before, after)
    np.testing.assert_array_equal(after, score_all_reference(model, x, np.random.default_rng(0))[0])


def test_base_sampler_setting():
    domain = ToyDomain(2)
    assert isinstance(make_base_sampler(domain, "auto"), UniformSampler)
    with pytest.raises(ValueError, match="no hand-crafted sampler"):
        make_base_sampler(domain, "handcrafted")
    with pytest.raises(ValueError, match="unknown base sampler"):
        make_base_sampler(domain, "gaussian")

    class Crafted(ToyDomain):
        def handcrafted_draw(self, state, ground_op, rng, max_tries=None):
            return np.array([0.75]), min(3, max_tries or 3)  # three internal tries

    crafted = Crafted(2)
    assert isinstance(make_base_sampler(crafted, "auto"), HandcraftedSampler)
    planner = SeSamEPlanner(
        crafted, PlannerConfig(max_samples_per_step=5), backend=InOrderPlanner(2)
    )
    task = crafted.sample_task(np.random.default_rng(0))
    result = planner.solve(task, HandcraftedSampler(crafted), np.random.default_rng(0))
    # Two calls, each spending 3 samples: B counts internal tries, M counts calls.
    assert result.solved and len(result.attempts) == 2 and result.num_samples == 6
    assert result.source_counts == {"handcrafted": 6}


def test_planner_source_counts_add_up_with_a_trained_mixture():
    domain, bank = toy_bank()
    planner = SeSamEPlanner(
        domain, PlannerConfig(max_samples_per_step=5), backend=InOrderPlanner(2)
    )
    sampler = MixtureSampler(domain, bank=bank)
    counts: dict[str, int] = {}
    drawn = 0
    for i in range(10):
        result = planner.solve(
            domain.sample_task(np.random.default_rng(i)), sampler, np.random.default_rng(i)
        )
        drawn += result.num_samples_drawn
        for source, n in result.source_counts.items():
            counts[source] = counts.get(source, 0) + n
    assert set(counts) <= {"specialized", "generic", "uniform"} and sum(counts.values()) == drawn
    assert counts.get("specialized", 0) > 0
    nsrt = NSRTSampler(domain, bank=bank)
    state = domain.sample_task(np.random.default_rng(0)).init
    assert (
        nsrt.sample(state, domain.operators[0].ground([domain.slots[0]]), np.random.default_rng(0))[
            1
        ]
        == "nsrt"
    )


class SpreadModel:
    """Candidates 0, 1, 2, ... whose predicted aux misses the param by 0.5, 0.4, 0.3, ..."""

    def __init__(self) -> None:
        self.calls = 0

    def draw_candidates(self, x, num, generator):
        """The DiffusionModel interface: `num` (params, predicted aux) at state x."""
        params = np.linspace(0.1, 0.9, num)[:, None]
        return params, params + np.linspace(0.5, 0.0, num)[:, None]


def test_best_of_n_lets_the_lowest_error_candidate_stand_for_its_component():
    domain, state, op = toy_call()
    weighting = GeometricWeighting(candidates_per_component=3)
    bank = fixed_bank(specialized=SpreadModel(), generic=SpreadModel())
    sampler = MixtureSampler(domain, weighting=weighting, bank=bank, candidate_batch_size=6)
    rng = np.random.default_rng(0)
    params, source = sampler.sample(state, op, rng)
    # The batch of 6 misses by 0.5, 0.4, ..., 0.0; a call takes 3 candidates of each component
    # and the best of them (miss 0.3, error 0.3 with n = 1) stands: weights 1/0.3, 1/0.3, 1/1.
    expected = (1 / 0.3) / (2 / 0.3 + 1.0)
    assert sampler.last_weights["specialized"] == pytest.approx(expected, rel=1e-5)
    assert sampler.last_weights["generic"] == pytest.approx(expected, rel=1e-5)
    if source != "uniform":
        assert params[0] == pytest.approx(np.linspace(0.1, 0.9, 6)[2])
    sampler.sample(state, op, rng)  # the next three: misses 0.2, 0.1, 0.0
    assert sampler.last_weights["specialized"] > 0.49
    with pytest.raises(ValueError, match="candidates_per_component"):
        GeometricWeighting(candidates_per_component=0)

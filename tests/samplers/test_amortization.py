"""Amortization in the learned samplers: joint refills, cached features, the mixture's cheap
component choice, and run-time sampling settings on a sampler's bank."""

import numpy as np
import pytest

from tamp_ll.models.diffusion import DiffusionModel
from tamp_ll.models.fitting import seeded_init
from tamp_ll.samplers.base import CandidateCache
from tamp_ll.samplers.mixture import MixtureSampler, choose_index
from tests.helpers.toy_bank import toy_bank
from tests.samplers.test_samplers import toy_call


def small_model(seed: int) -> DiffusionModel:
    model = seeded_init(
        seed, DiffusionModel, 2, 1, 1, [0.0], [1.0], {"hidden_dim": 16, "sampling_steps": 10}
    )
    return model.eval()


def test_choose_index_is_numpy_choice_draw_for_draw():
    weights_rng = np.random.default_rng(0)
    for trial in range(300):
        raw = weights_rng.uniform(0.0, 1.0, size=1 + trial % 4)
        weights = list(raw / raw.sum())
        mine, numpy_rng = np.random.default_rng(trial), np.random.default_rng(trial)
        assert choose_index(weights, mine) == int(numpy_rng.choice(len(weights), p=weights))
        assert mine.random() == numpy_rng.random()  # both consumed the same draws


def test_joint_refill_equals_one_draw_after_the_other():
    spec, gen = small_model(0), small_model(1)
    x = np.array([0.3, -0.2])
    joint, apart = CandidateCache(5), CandidateCache(5)
    rng_joint, rng_apart = np.random.default_rng(3), np.random.default_rng(3)
    for _ in range(12):  # three refills of each batch
        pair = joint.draw_each([("s", "k", spec), ("g", "k", gen)], x, rng_joint)
        first = apart.draw("s", "k", spec, x, rng_apart)
        second = apart.draw("g", "k", gen, x, rng_apart)
        for (params, aux, error), (ref_params, ref_aux) in zip(pair, (first, second), strict=True):
            assert error is None  # no scorer given
            np.testing.assert_allclose(params, ref_params, atol=1e-6)
            np.testing.assert_allclose(aux, ref_aux, atol=1e-6)
    assert rng_joint.random() == rng_apart.random()  # the same seeds were taken
    assert joint.joint_passes == 3 and apart.joint_passes == 0
    assert joint.reverse_passes == apart.reverse_passes == 6
    assert joint.candidates_drawn == 30 and joint.candidates_used == 24


def test_mixture_computes_features_once_per_state_and_operator():
    domain, bank = toy_bank()
    calls = []
    features = domain.features
    domain.features = lambda state, objects: calls.append(1) or features(state, objects)
    sampler = MixtureSampler(domain, bank=bank)
    _, state, op = toy_call()
    rng = np.random.default_rng(0)
    for _ in range(10):
        sampler.sample(state, op, rng)
    assert len(calls) == 1
    other = state.with_updates({domain.slots[0]: np.array([0.3, 0.0])})
    sampler.sample(other, op, rng)
    assert len(calls) == 2
    assert sampler.cache.joint_passes >= 1  # specialized and generic refilled together


def test_mixture_draws_the_same_with_numpy_and_torch_passes():
    domain, bank = toy_bank()
    _, state, op = toy_call()
    draws = {}
    for backend in ("numpy", "torch"):
        sampler = MixtureSampler(domain, bank=bank)
        sampler.use_sampling_settings({"sampling_backend": backend, "candidate_batch_size": 6})
        rng = np.random.default_rng(5)
        draws[backend] = [sampler.sample(state, op, rng) for _ in range(20)]
    for (p_fast, s_fast), (p_ref, s_ref) in zip(draws["numpy"], draws["torch"], strict=True):
        assert s_fast == s_ref
        np.testing.assert_allclose(p_fast, p_ref, atol=1e-5)


def test_use_sampling_settings_sets_k_and_the_cache_batch():
    domain, bank = toy_bank()
    sampler = MixtureSampler(domain, bank=bank)
    applied = sampler.use_sampling_settings(
        {"hidden_dim": 999, "sampling_steps": 4, "candidate_batch_size": 3}
    )
    assert applied == {"sampling_steps": 4, "candidate_batch_size": 3}
    assert sampler.cache.batch_size == 3
    diffusion = [m for _, _, m in bank.models() if isinstance(m, DiffusionModel)]
    assert diffusion and {m.config.reverse_steps for m in diffusion} == {4}
    with pytest.raises(ValueError, match="model.sampling_steps"):
        sampler.use_sampling_settings({"sampling_steps": 500})


def test_scored_batches_give_the_same_errors_as_scoring_each_call():
    from tamp_ll.samplers.weighting import GeometricWeighting, aux_error
    from tests.helpers.toy_domain import ToyDomain

    domain = ToyDomain(2)
    state = domain.sample_task(np.random.default_rng(0)).init
    op = domain.operators[0].ground([domain.slots[0]])
    model = small_model(0)
    norm = np.array([0.4])
    cache = CandidateCache(6)
    weighting = GeometricWeighting()

    def scorer(params, predicted):
        return weighting.batch_errors(domain, state, op, params, predicted, norm)

    rng = np.random.default_rng(0)
    x = domain.features(state, op.objects)
    for _ in range(8):
        ((params, predicted, error),) = cache.draw_each([("s", "k", model)], x, rng, scorer)
        expected = aux_error(predicted, domain.aux_signals(state, op, params), norm)
        assert error == pytest.approx(expected, rel=1e-12)

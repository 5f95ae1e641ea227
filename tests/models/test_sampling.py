"""Few-step sampling: schedules, k = T reproducing the ancestral sampler, the NumPy fast path,
the stacked pair pass, the settings' validation and how run-time overrides reach a bank."""

import math

import numpy as np
import pytest
import torch

from tamp_ll.models.bank import ModelBank
from tamp_ll.models.config import DEFAULT_SAMPLING_STEPS, DiffusionConfig
from tamp_ll.models.diffusion import DiffusionModel
from tamp_ll.models.fitting import seeded_init
from tamp_ll.models.sampling import (
    apply_sampling_settings,
    draw_candidates_jointly,
    joint_denoiser,
    reverse_schedule,
    sampling_timesteps,
)
from tamp_ll.models.scaling import unit_to_box

X_DIM, PHI_DIM, Z_DIM = 5, 2, 3
LOW, HIGH = [0.0, -3.0], [1.0, 3.0]
TOLERANCE = 1e-5  # float32 NumPy against float32 torch: a few ulps, amplified by 1/sqrt(a_T)


def make_model(seed: int = 0, **config) -> DiffusionModel:
    """A small untrained model with non-trivial input / output ranges."""
    model = seeded_init(
        seed, DiffusionModel, X_DIM, PHI_DIM, Z_DIM, LOW, HIGH, {"hidden_dim": 32, **config}
    )
    rng = np.random.default_rng(seed)
    model.fit_ranges(rng.uniform(-2, 5, (50, X_DIM)), rng.uniform(0, 4, (50, Z_DIM)))
    return model.eval()


@torch.inference_mode()
def original_ancestral_sample(model, x, generator):
    """The sampler before few-step sampling existed, verbatim (100 ancestral DDPM steps)."""
    xs = model.scale_x(np.atleast_2d(x))
    n = xs.shape[0]
    predict = model._noise_predictor(xs)
    phi = torch.randn(n, model.phi_dim, generator=generator)
    betas = model.betas.double().tolist()
    alpha_bar = model.alpha_bar.double().tolist()
    for step in range(model.config.num_diffusion_steps, 0, -1):
        eps = predict(phi, step)
        a_t, a_prev, beta = alpha_bar[step], alpha_bar[step - 1], betas[step]
        phi0 = ((phi - math.sqrt(1 - a_t) * eps) / math.sqrt(a_t)).clamp_(-1.0, 1.0)
        phi = (math.sqrt(a_prev) * beta / (1 - a_t)) * phi0 + (
            math.sqrt(1 - beta) * (1 - a_prev) / (1 - a_t)
        ) * phi
        if step > 1:
            std = math.sqrt(beta * (1 - a_prev) / (1 - a_t))
            phi = phi + std * torch.randn(n, model.phi_dim, generator=generator)
    scaled = phi.clamp(-1.0, 1.0).double().numpy()
    return unit_to_box(scaled, model.param_low.numpy(), model.param_high.numpy())


def features(n: int, seed: int = 1) -> np.ndarray:
    return np.random.default_rng(seed).uniform(-2, 5, (n, X_DIM))


def test_timesteps_are_strided_from_t_down():
    assert sampling_timesteps(100, 100) == list(range(100, 0, -1))
    assert sampling_timesteps(100, 5) == [100, 80, 60, 40, 20]
    assert sampling_timesteps(100, 1) == [100]
    assert sampling_timesteps(10, 3) == [10, 7, 4]
    for bad in (0, 101):
        with pytest.raises(ValueError, match="sampling steps"):
            sampling_timesteps(100, bad)


def test_schedule_coefficients_follow_ddpm_and_ddim():
    model = make_model()
    alpha_bar, betas = model.alpha_bar.double().tolist(), model.betas.double().tolist()
    full = reverse_schedule(alpha_bar, betas, 100, 1.0)
    step = full[40]  # t = 60 -> 59: the DDPM posterior of the trained beta
    a_t, a_prev, beta = alpha_bar[60], alpha_bar[59], betas[60]
    assert (step.t, step.prev) == (60, 59)
    assert step.clean_coef == math.sqrt(a_prev) * beta / (1 - a_t)
    assert step.std == math.sqrt(beta * (1 - a_prev) / (1 - a_t))
    assert full[-1].std == 0.0  # no noise on the last step
    # Strided eta = 1 is the DDIM form with sigma at its posterior value (continuous in eta).
    for eta_one, almost in zip(
        reverse_schedule(alpha_bar, betas, 10, 1.0),
        reverse_schedule(alpha_bar, betas, 10, 1.0 - 1e-12),
        strict=True,
    ):
        # (1 - a_s - sigma^2 cancels near eta = 1: agreement to 1e-5, not to the last bit)
        assert eta_one.clean_coef == pytest.approx(almost.clean_coef, rel=1e-5)
        assert eta_one.current_coef == pytest.approx(almost.current_coef, rel=1e-5)
        assert eta_one.std == pytest.approx(almost.std, rel=1e-5)
    deterministic = reverse_schedule(alpha_bar, betas, 10, 0.0)
    assert all(s.std == 0.0 for s in deterministic)
    first = deterministic[0]  # DDIM: x_s = sqrt(a_s) x0 + sqrt(1 - a_s) eps
    a_t, a_s = alpha_bar[first.t], alpha_bar[first.prev]
    assert first.current_coef == pytest.approx(math.sqrt(1 - a_s) / math.sqrt(1 - a_t))


def test_k_equals_t_reproduces_the_original_sampler_exactly():
    model = make_model(sampling_steps=100, sampling_backend="torch")
    x = features(40)
    expected = original_ancestral_sample(model, x, torch.Generator().manual_seed(7))
    drawn = model.sample(x, torch.Generator().manual_seed(7))
    np.testing.assert_array_equal(drawn, expected)
    # The candidate cache's pass: the same draws at one state, and the aux head on them.
    params, aux = model.draw_candidates(x[0], 25, torch.Generator().manual_seed(3))
    same = original_ancestral_sample(
        model, np.repeat(x[:1], 25, 0), torch.Generator().manual_seed(3)
    )
    np.testing.assert_array_equal(params, same)
    np.testing.assert_array_equal(aux, model.predict_aux(x[0], same))


@pytest.mark.parametrize("k", [100, 20, 5, 1])
@pytest.mark.parametrize("eta", [1.0, 0.5, 0.0])
def test_numpy_pass_matches_the_torch_reference(k, eta):
    model = make_model(sampling_steps=k, sampling_eta=eta)
    x = features(30)
    fast = model.sample(x, torch.Generator().manual_seed(11))
    reference = model.sample_reference(x, torch.Generator().manual_seed(11))
    np.testing.assert_allclose(fast, reference, atol=TOLERANCE * 6)  # box width 6
    params, aux = model.draw_candidates(x[3], 25, torch.Generator().manual_seed(2))
    model.set_sampling(sampling_backend="torch")
    ref_params, ref_aux = model.draw_candidates(x[3], 25, torch.Generator().manual_seed(2))
    np.testing.assert_allclose(params, ref_params, atol=TOLERANCE * 6)
    np.testing.assert_allclose(aux, ref_aux, atol=TOLERANCE * 4)


def test_numpy_pass_follows_weight_changes():
    model = make_model(sampling_steps=10)
    x = features(8)
    model.sample(x, torch.Generator().manual_seed(0))  # builds the NumPy copy
    with torch.no_grad():
        model.noise_head.bias.add_(0.5)
    np.testing.assert_allclose(
        model.sample(x, torch.Generator().manual_seed(0)),
        model.sample_reference(x, torch.Generator().manual_seed(0)),
        atol=TOLERANCE * 6,
    )


def test_cached_numpy_copies_serve_only_their_own_models():
    first, twin = make_model(0), make_model(0)  # same shape, same weights, same counters
    denoiser = joint_denoiser([first])
    assert denoiser.is_current([first]) and not denoiser.is_current([twin])
    assert joint_denoiser([first]) is denoiser
    with torch.no_grad():
        first.trunk[0].weight.mul_(2.0)
    assert not denoiser.is_current([first])


def test_stacked_pair_pass_matches_each_model_alone():
    spec, gen = make_model(0, sampling_steps=10), make_model(1, sampling_steps=10)
    x = features(1)[0]
    pair = draw_candidates_jointly(
        [spec, gen], x, 25, [torch.Generator().manual_seed(s) for s in (4, 5)]
    )
    for model, seed, (params, aux) in zip((spec, gen), (4, 5), pair, strict=True):
        alone = model.draw_candidates(x, 25, torch.Generator().manual_seed(seed))
        np.testing.assert_allclose(params, alone[0], atol=TOLERANCE)
        np.testing.assert_allclose(aux, alone[1], atol=TOLERANCE)
    other = make_model(2, sampling_steps=5)  # a different k: drawn one by one
    mixed = draw_candidates_jointly(
        [spec, other], x, 4, [torch.Generator().manual_seed(s) for s in (4, 6)]
    )
    np.testing.assert_allclose(
        mixed[1][0], other.draw_candidates(x, 4, torch.Generator().manual_seed(6))[0]
    )


def test_deterministic_ddim_draws_only_the_starting_noise():
    model = make_model(sampling_steps=10, sampling_eta=0.0)
    generator = torch.Generator().manual_seed(9)
    model.sample(features(6), generator)
    after = torch.Generator().manual_seed(9)
    torch.randn(6, PHI_DIM, generator=after)
    assert torch.equal(generator.get_state(), after.get_state())


def test_sampling_settings_are_validated():
    assert DiffusionConfig().reverse_steps == DEFAULT_SAMPLING_STEPS
    assert DiffusionConfig(num_diffusion_steps=4).reverse_steps == 4  # default capped at T
    assert DiffusionConfig(sampling_steps=7).reverse_steps == 7
    for bad in (0, 101, True, 2.5):
        with pytest.raises(ValueError, match="model.sampling_steps"):
            DiffusionConfig(sampling_steps=bad)
    with pytest.raises(ValueError, match="model.sampling_steps"):
        DiffusionConfig(num_diffusion_steps=10, sampling_steps=20)
    for bad in (-0.1, 1.5, float("nan"), True):
        with pytest.raises(ValueError, match="model.sampling_eta"):
            DiffusionConfig(sampling_eta=bad)
    with pytest.raises(ValueError, match="model.sampling_backend"):
        DiffusionConfig(sampling_backend="jax")


def test_run_time_settings_reach_a_loaded_bank_and_its_workers():
    bank = ModelBank({"hidden_dim": 32, "num_diffusion_steps": 50}, aux_norm={})
    model = make_model(num_diffusion_steps=50)
    bank.put("specialized", "Fill[slot]", model)
    run_model_config = {"epochs": 7, "sampling_steps": 5, "sampling_eta": 0.0}
    applied = apply_sampling_settings(bank, run_model_config)
    assert applied == {"sampling_steps": 5, "sampling_eta": 0.0}  # training fields stay
    assert model.config.reverse_steps == 5 and model.config.sampling_eta == 0.0
    assert bank.config.epochs != 7
    rebuilt = ModelBank.from_state(bank.state())  # what a worker process builds
    copy = rebuilt.get("specialized", "Fill[slot]")
    assert copy.config.reverse_steps == 5 and copy.config.sampling_eta == 0.0
    x = features(4)
    np.testing.assert_allclose(
        copy.sample(x, torch.Generator().manual_seed(1)),
        model.sample(x, torch.Generator().manual_seed(1)),
    )
    with pytest.raises(ValueError, match="model.sampling_steps"):
        apply_sampling_settings(bank, {"sampling_steps": 80})  # above the stored T = 50
    with pytest.raises(ValueError, match="not a sampling setting"):
        model.set_sampling(hidden_dim=8)

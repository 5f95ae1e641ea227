"""The diffusion model: schedule, fast path, reference values, a bimodal fit, the aux head."""

import numpy as np
import pytest
import torch

from tamp_ll.learning.datamodules import RetrainDataModule
from tamp_ll.models.config import DiffusionConfig
from tamp_ll.models.diffusion import DiffusionModel, cosine_betas

MODES = np.array([[-0.5, -0.5], [0.5, 0.5]])


def test_cosine_schedule_is_clipped_and_monotone():
    betas = cosine_betas(100, 0.008, 1e-4, 0.9999)
    assert betas.shape == (100,)
    assert betas.min() >= 1e-4 and betas.max() <= 0.9999
    assert np.all(np.diff(betas) >= -1e-12)  # noise grows with t
    alpha_bar = np.cumprod(1 - betas)
    assert alpha_bar[0] > 0.999 and alpha_bar[-1] < 1e-3


def fit(model, x, phi, z, epochs, seed=0):
    """Fit ranges (first fit) and train on all rows, as an offline fit does."""
    if not bool(model.is_fitted):
        model.fit_ranges(x, z)
    tensors = model.training_tensors(x, phi, z)
    return model.fit(RetrainDataModule(tensors, None, 512, seed), epochs, seed)


def test_reverse_step_matches_hand_computed_values_in_a_shifted_box():
    # T = 2 steps and a noise head that predicts zero: each step is the posterior mean of the
    # clipped clean estimate; the box [2, 6] maps [-1, 1] onto it.
    model = DiffusionModel(1, 1, 1, [2.0], [6.0], {"hidden_dim": 4, "num_diffusion_steps": 2})
    with torch.no_grad():
        model.noise_head.weight.zero_()
        model.noise_head.bias.zero_()
    generator = torch.Generator().manual_seed(0)
    start = torch.randn(1, 1, generator=torch.Generator().manual_seed(0)).item()
    noise = torch.randn(2, 1, generator=generator)[1].item()  # the draw after phi_T
    a = model.alpha_bar.double().tolist()
    b = model.betas.double().tolist()
    phi = start
    for step in (2, 1):
        clean = min(1.0, max(-1.0, phi / a[step] ** 0.5))
        phi = (a[step - 1] ** 0.5 * b[step] / (1 - a[step])) * clean + (
            (1 - b[step]) ** 0.5 * (1 - a[step - 1]) / (1 - a[step])
        ) * phi
        if step > 1:
            phi += (b[step] * (1 - a[step - 1]) / (1 - a[step])) ** 0.5 * noise
    expected = 2.0 + (min(1.0, max(-1.0, phi)) + 1.0) * 0.5 * 4.0
    drawn = model.sample(np.zeros((1, 1)), torch.Generator().manual_seed(0))
    assert drawn[0, 0] == pytest.approx(expected, abs=1e-6)


def test_fast_reverse_path_matches_predict_noise():
    model = DiffusionModel(3, 2, 1, [0, 0], [1, 1], {"hidden_dim": 32})
    xs = torch.randn(5, 3)
    phi = torch.randn(5, 2)
    predict = model._noise_predictor(xs)
    for step in (1, 37, 100):
        t = torch.full((5,), step, dtype=torch.long)
        torch.testing.assert_close(predict(phi, step), model.predict_noise(xs, phi, t))


@pytest.fixture(scope="module")
def bimodal_model():
    rng = np.random.default_rng(0)
    n = 1000
    phi = MODES[rng.integers(0, 2, n)] + 0.05 * rng.standard_normal((n, 2))
    x = np.zeros((n, 1))
    model = DiffusionModel(1, 2, 2, [-1.0, -1.0], [1.0, 1.0])
    fit(model, x, phi, phi.copy(), epochs=300)
    return model


def mode_shares(model, steps):
    """(share near either mode, share near each mode) of 2000 draws with k = steps."""
    model.set_sampling(sampling_steps=steps)
    samples = model.sample(np.zeros((2000, 1)), torch.Generator().manual_seed(1))
    model.set_sampling(sampling_steps=None)
    distances = np.linalg.norm(samples[:, None, :] - MODES[None], axis=2)
    near = distances.min(axis=1) < 0.2  # tolerance: 4 standard deviations of each mode
    return near.mean(), [(distances[:, k] < 0.2).mean() for k in range(2)]


def test_bimodal_distribution_covers_both_modes_and_little_else(bimodal_model):
    near, share = mode_shares(bimodal_model, 100)  # k = T: the full ancestral sampler
    assert near >= 0.9  # at most 10% of the mass away from both modes
    assert min(share) >= 0.35  # each mode keeps at least 35% (data: 50/50)


def test_few_step_sampling_keeps_both_modes(bimodal_model):
    # Fewer steps blur a density fit (docs/performance.md): k = 10 still puts ~90% of the
    # mass on the modes and keeps both; k = 5 loses more.
    near, share = mode_shares(bimodal_model, 10)
    assert near >= 0.8 and min(share) >= 0.35


def test_sampling_is_seeded(bimodal_model):
    a = bimodal_model.sample(np.zeros((10, 1)), torch.Generator().manual_seed(5))
    b = bimodal_model.sample(np.zeros((10, 1)), torch.Generator().manual_seed(5))
    c = bimodal_model.sample(np.zeros((10, 1)), torch.Generator().manual_seed(6))
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a, c)


def test_aux_head_error_is_lower_near_training_data():
    rng = np.random.default_rng(0)
    n = 1000
    x = rng.uniform(0.0, 1.0, (n, 2))
    phi = rng.uniform(-1.0, 1.0, (n, 1))
    z = np.stack([x[:, 0] * phi[:, 0], x[:, 1] + phi[:, 0]], axis=1)
    model = DiffusionModel(2, 1, 2, [-1.0], [1.0], {"hidden_dim": 64})
    fit(model, x, phi, z, epochs=300)

    def error(x_test):
        phi_test = rng.uniform(-1.0, 1.0, (len(x_test), 1))
        z_test = np.stack([x_test[:, 0] * phi_test[:, 0], x_test[:, 1] + phi_test[:, 0]], axis=1)
        rows = [model.predict_aux(x_test[i], phi_test[i : i + 1])[0] for i in range(len(x_test))]
        return np.mean(np.linalg.norm(np.array(rows) - z_test, axis=1))

    near = error(rng.uniform(0.0, 1.0, (200, 2)))
    far = error(rng.uniform(4.0, 6.0, (200, 2)))
    assert near < 0.1
    assert far > 5 * near


def test_scaling_ranges_come_from_the_first_fit():
    model = DiffusionModel(1, 1, 1, [0.0], [1.0], {"hidden_dim": 8})
    fit(model, np.array([[2.0], [12.0]]), np.array([[0.2], [0.4]]), np.array([[0.0], [0.5]]), 1)
    assert model.x_low.item() == 2.0 and model.x_span.item() == 10.0
    assert model.z_low.item() == 0.0 and model.z_span.item() == 1.0  # range < 1: shift only
    fit(model, np.array([[100.0], [300.0]]), np.array([[0.2], [0.4]]), np.array([[5.0], [9.0]]), 1)
    assert model.x_low.item() == 2.0 and model.x_span.item() == 10.0


def test_optimizer_state_carries_over_between_fits():
    model = DiffusionModel(1, 1, 1, [0.0], [1.0], {"hidden_dim": 8})
    x, phi = np.zeros((4, 1)), np.full((4, 1), 0.5)
    assert model.optimizer_state is None
    fit(model, x, phi, phi, 3)
    steps = model.optimizer_state["state"][0]["step"].item()
    assert steps == 3  # one batch per epoch
    fit(model, x, phi, phi, 2)
    assert model.optimizer_state["state"][0]["step"].item() == 5
    model.reset_optimizer()
    fit(model, x, phi, phi, 1)
    assert model.optimizer_state["state"][0]["step"].item() == 1


def test_unknown_or_impossible_model_settings_are_named():
    with pytest.raises(ValueError, match="hidden_size"):
        DiffusionConfig.from_dict({"hidden_size": 3})
    with pytest.raises(ValueError, match="model.epochs must be a positive integer"):
        DiffusionConfig(epochs=0)
    with pytest.raises(ValueError, match="model.candidate_batch_size"):
        DiffusionConfig(candidate_batch_size=-3)


@pytest.mark.parametrize(("steps", "eta"), [(100, 1.0), (10, 1.0), (10, 0.0), (5, 1.0)])
def test_numpy_pass_matches_the_reference_on_a_trained_model(bimodal_model, steps, eta):
    bimodal_model.set_sampling(sampling_steps=steps, sampling_eta=eta)
    x = np.zeros((300, 1))  # above NUMPY_PRODUCT_ROWS: the torch-products branch too
    fast = bimodal_model.sample(x, torch.Generator().manual_seed(4))
    reference = bimodal_model.sample_reference(x, torch.Generator().manual_seed(4))
    bimodal_model.set_sampling(sampling_steps=None, sampling_eta=1.0)
    np.testing.assert_allclose(fast, reference, atol=1e-4)

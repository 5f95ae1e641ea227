"""A conditional DDPM over controller parameters with an auxiliary head (docs/architecture.md)."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, cast

import numpy as np
import torch
from torch import nn

from tamp_ll.models.config import DiffusionConfig, TrainerSettings
from tamp_ll.models.fitting import Batch, Holdout, fit_module
from tamp_ll.models.sampling import (
    SAMPLING_FIELDS,
    NumpyDenoiser,
    ReverseStep,
    joint_denoiser,
    model_schedule,
)
from tamp_ll.models.scaling import as_tensor, box_to_unit, fit_range, unit_to_box
from tamp_ll.models.warm_start import WarmStartedModule

MIN_TIME_EMBEDDING_DIM = 8


def cosine_betas(num_steps: int, s: float, beta_min: float, beta_max: float) -> np.ndarray:
    """Nichol & Dhariwal's cosine schedule, betas clipped to [beta_min, beta_max]."""
    t = np.arange(num_steps + 1, dtype=np.float64) / num_steps
    f = np.cos((t + s) / (1 + s) * math.pi / 2) ** 2
    alpha_bar = f / f[0]
    betas = 1.0 - alpha_bar[1:] / alpha_bar[:-1]
    return np.clip(betas, beta_min, beta_max)


def sinusoidal_embedding(t: torch.Tensor, dim: int) -> torch.Tensor:
    """Transformer-style embedding of integer time steps, (n,) -> (n, dim)."""
    half = dim // 2
    freqs = torch.exp(-math.log(10_000.0) * torch.arange(half, device=t.device) / max(half, 1))
    angles = t.float()[:, None] * freqs[None, :]
    emb = torch.cat([torch.sin(angles), torch.cos(angles)], dim=1)
    if dim % 2:
        emb = torch.cat([emb, emb.new_zeros(emb.shape[0], 1)], dim=1)
    return emb


class DiffusionModel(WarmStartedModule):
    """Noise head and aux head over a shared MLP trunk of [scaled x, phi_t, emb(t)].

    The aux head reads the trunk at (x, clean phi, t = 0) and predicts the aux signals z;
    its error at planning time measures how well the model knows that region.
    """

    # Buffers (`register_buffer`), declared so that the type checker knows them as tensors.
    betas: torch.Tensor
    alpha_bar: torch.Tensor
    param_low: torch.Tensor
    param_high: torch.Tensor
    x_low: torch.Tensor
    x_span: torch.Tensor
    z_low: torch.Tensor
    z_span: torch.Tensor
    is_fitted: torch.Tensor

    def __init__(
        self,
        x_dim: int,
        phi_dim: int,
        z_dim: int,
        param_low: list[float],
        param_high: list[float],
        config: dict[str, Any] | None = None,
    ) -> None:
        super().__init__()
        self.save_hyperparameters()
        self.config = DiffusionConfig.from_dict(config or {})
        cfg = self.config
        self.x_dim, self.phi_dim, self.z_dim = x_dim, phi_dim, z_dim
        # The paper embeds t with the feature dimension; at least 8 so tiny inputs still
        # resolve 100 steps.
        self.time_dim = cfg.time_embedding_dim or max(x_dim, MIN_TIME_EMBEDDING_DIM)
        layers: list[nn.Module] = []
        width = x_dim + phi_dim + self.time_dim
        for _ in range(cfg.num_hidden_layers):
            layers += [nn.Linear(width, cfg.hidden_dim), nn.ReLU()]
            width = cfg.hidden_dim
        self.trunk = nn.Sequential(*layers)
        self.noise_head = nn.Linear(width, phi_dim)
        self.aux_head = nn.Linear(width, z_dim)
        betas = torch.tensor(
            cosine_betas(cfg.num_diffusion_steps, cfg.cosine_s, cfg.beta_min, cfg.beta_max),
            dtype=torch.float32,
        )
        alpha_bar = torch.cat([torch.ones(1), torch.cumprod(1.0 - betas, dim=0)])
        self.register_buffer("betas", torch.cat([torch.zeros(1), betas]))  # index 1..T
        self.register_buffer("alpha_bar", alpha_bar)  # index 0..T, alpha_bar[0] = 1
        self.register_buffer("param_low", torch.tensor(param_low, dtype=torch.float64))
        self.register_buffer("param_high", torch.tensor(param_high, dtype=torch.float64))
        # Ranges of x and z, fitted at the first fit and then kept (docs/architecture.md).
        self.register_buffer("x_low", torch.zeros(x_dim, dtype=torch.float64))
        self.register_buffer("x_span", torch.ones(x_dim, dtype=torch.float64))
        self.register_buffer("z_low", torch.zeros(z_dim, dtype=torch.float64))
        self.register_buffer("z_span", torch.ones(z_dim, dtype=torch.float64))
        self.register_buffer("is_fitted", torch.zeros((), dtype=torch.bool))
        # Adam's moments, kept between fits so finetune / replay continue the optimizer too.
        self.optimizer_state: dict[str, Any] | None = None

    # ----- network --------------------------------------------------------------------
    def _features(self, x: torch.Tensor, phi: torch.Tensor, t: torch.Tensor) -> torch.Tensor:
        return self.trunk(torch.cat([x, phi, sinusoidal_embedding(t, self.time_dim)], dim=1))

    def predict_noise(self, x: torch.Tensor, phi_t: torch.Tensor, t: torch.Tensor) -> torch.Tensor:
        """Noise estimate at diffusion step t (scaled inputs)."""
        return self.noise_head(self._features(x, phi_t, t))

    def predict_aux_scaled(self, x: torch.Tensor, phi: torch.Tensor) -> torch.Tensor:
        """Aux prediction at t = 0 with clean phi (scaled inputs and output)."""
        t = torch.zeros(x.shape[0], dtype=torch.long, device=x.device)
        return self.aux_head(self._features(x, phi, t))

    # ----- training -------------------------------------------------------------------
    def part_loss(self, x: torch.Tensor, phi0: torch.Tensor, z: torch.Tensor) -> torch.Tensor:
        """Noise MSE at a random step plus the aux MSE at t = 0, for one minibatch."""
        steps = self.config.num_diffusion_steps
        t = torch.randint(1, steps + 1, (x.shape[0],), device=x.device)
        noise = torch.randn_like(phi0)
        a = self.alpha_bar[t][:, None]
        phi_t = a.sqrt() * phi0 + (1 - a).sqrt() * noise
        noise_loss = nn.functional.mse_loss(self.predict_noise(x, phi_t, t), noise)
        aux_loss = nn.functional.mse_loss(self.predict_aux_scaled(x, phi0), z)
        return noise_loss + self.config.aux_loss_weight * aux_loss

    def training_step(self, batch: Batch, batch_idx: int) -> torch.Tensor:
        """Sum of the parts' losses (one part, or old + new under replay)."""
        return cast(torch.Tensor, sum(self.part_loss(*part) for part in batch))

    def reset_optimizer(self) -> None:
        """Forget Adam's moments (a fresh fit)."""
        self.optimizer_state = None

    def fit_ranges(self, x: np.ndarray, z: np.ndarray) -> None:
        """Fit the x / z input and target ranges (at the first fit, or when retraining)."""
        for name, values in (("x", x), ("z", z)):
            low, span = getattr(self, f"{name}_low"), getattr(self, f"{name}_span")
            fitted_low, fitted_span = fit_range(values)
            low.copy_(torch.as_tensor(fitted_low))
            span.copy_(torch.as_tensor(fitted_span))

    def training_tensors(
        self, x: np.ndarray, phi: np.ndarray, z: np.ndarray
    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """Scaled (x, phi, z) as the network sees them."""
        return self.scale_x(x), self.scale_phi(phi), self.scale_z(z)

    def scale_x(self, x: np.ndarray) -> torch.Tensor:
        """Features -> network input."""
        return as_tensor((np.asarray(x, dtype=float) - self.x_low.numpy()) / self.x_span.numpy())

    def scale_z(self, z: np.ndarray) -> torch.Tensor:
        """Aux signals -> aux-head target."""
        return as_tensor((np.asarray(z, dtype=float) - self.z_low.numpy()) / self.z_span.numpy())

    def scale_phi(self, phi: np.ndarray) -> torch.Tensor:
        """Params in the box -> [-1, 1]."""
        return as_tensor(box_to_unit(phi, self.param_low.numpy(), self.param_high.numpy()))

    def fit(
        self,
        datamodule: Any,
        epochs: int,
        seed: int,
        trainer: TrainerSettings | None = None,
        holdout: Holdout | None = None,
    ) -> int:
        """Train on a DataModule's pre-batched tensors (scoring `holdout` after each epoch);
        returns the gradient steps taken."""
        self.train()
        steps = fit_module(self, datamodule, epochs, seed, trainer, holdout)
        self.is_fitted.fill_(True)
        self.eval()
        return steps

    # ----- sampling -------------------------------------------------------------------
    @property
    def first_layer(self) -> nn.Linear:
        """The trunk's input layer over [scaled x, phi_t, emb(t)]."""
        return cast(nn.Linear, self.trunk[0])

    def time_terms(self) -> torch.Tensor:
        """The first layer's t term at every step 0..T, (T + 1, hidden_dim)."""
        w_t = self.first_layer.weight[:, self.x_dim + self.phi_dim :]
        steps = torch.arange(self.config.num_diffusion_steps + 1)
        return sinusoidal_embedding(steps, self.time_dim) @ w_t.T

    def _noise_predictor(self, xs: torch.Tensor) -> Callable[[torch.Tensor, int], torch.Tensor]:
        """predict_noise with x fixed: the first layer's x and t terms are computed once.

        Same weights and result as `predict_noise`, about 4x faster on a CPU, where the
        reverse process is dominated by per-operation overhead.
        """
        first = self.first_layer
        w_x, w_phi, _ = first.weight.split([self.x_dim, self.phi_dim, self.time_dim], dim=1)
        base = xs @ w_x.T + first.bias
        time_terms = self.time_terms()
        rest = self.trunk[1:]

        def predict(phi: torch.Tensor, step: int) -> torch.Tensor:
            return self.noise_head(rest(base + phi @ w_phi.T + time_terms[step]))

        return predict

    def set_sampling(self, **settings: Any) -> None:
        """Replace run-time sampling settings (`SAMPLING_FIELDS`); the network is untouched.

        The new settings are validated with the rest of the config and stored in the
        hyperparameters too, so a bank's `state()` hands them on to worker processes.
        """
        unknown = sorted(set(settings) - set(SAMPLING_FIELDS))
        if unknown:
            raise ValueError(f"not a sampling setting: {', '.join(unknown)}")
        values = {**dict(self.hparams.get("config") or {}), **settings}
        self.config = DiffusionConfig.from_dict(values)
        self.hparams["config"] = values

    def reverse_schedule(self) -> tuple[ReverseStep, ...]:
        """The reverse steps of one draw under the configured k and eta."""
        return model_schedule(self, self.config.reverse_steps, self.config.sampling_eta)

    def _numpy_denoiser(self) -> NumpyDenoiser:
        """The float32 NumPy copy of this model (cached outside it, rebuilt when it changes)."""
        return joint_denoiser([self])

    @torch.inference_mode()
    def sample(self, x: np.ndarray, generator: torch.Generator) -> np.ndarray:
        """One draw per row of x (n, x_dim) -> params (n, phi_dim) in the box.

        k = `model.sampling_steps` strided steps with `model.sampling_eta` (models/sampling.py);
        `model.sampling_backend` picks the NumPy pass or the torch reference.
        """
        x = np.atleast_2d(x)
        if self.config.sampling_backend == "torch":
            return self.sample_reference(x, generator)
        k, eta = self.config.reverse_steps, self.config.sampling_eta
        params, _ = self._numpy_denoiser().reverse(x[None], len(x), k, eta, [generator])
        return params[0]

    @torch.inference_mode()
    def sample_reference(self, x: np.ndarray, generator: torch.Generator) -> np.ndarray:
        """`sample` with torch ops: at k = T, eta = 1 exactly the original ancestral sampler."""
        xs = self.scale_x(np.atleast_2d(x))
        n = xs.shape[0]
        predict = self._noise_predictor(xs)
        phi = torch.randn(n, self.phi_dim, generator=generator)
        for step in self.reverse_schedule():
            eps = predict(phi, step.t)
            # Predict the clean params, clip them to the box, then step to the previous kept t.
            phi0 = ((phi - step.noise_scale * eps) / step.signal_scale).clamp_(-1.0, 1.0)
            phi = step.clean_coef * phi0 + step.current_coef * phi
            if step.std > 0:
                phi = phi + step.std * torch.randn(n, self.phi_dim, generator=generator)
        scaled = phi.clamp(-1.0, 1.0).double().numpy()
        return unit_to_box(scaled, self.param_low.numpy(), self.param_high.numpy())

    @torch.inference_mode()
    def draw_candidates(
        self, x: np.ndarray, num: int, generator: torch.Generator
    ) -> tuple[np.ndarray, np.ndarray]:
        """`num` draws at one state x (x_dim,) and the aux the model predicts for each."""
        x = np.asarray(x, dtype=float)
        if self.config.sampling_backend == "torch":
            params = self.sample_reference(np.repeat(x[None, :], num, axis=0), generator)
            return params, self.predict_aux(x, params)
        xs = x.reshape(1, 1, self.x_dim)
        k, eta = self.config.reverse_steps, self.config.sampling_eta
        params, aux = self._numpy_denoiser().reverse(xs, num, k, eta, [generator])
        return params[0], aux[0]

    @torch.inference_mode()
    def predict_aux(self, x: np.ndarray, phi: np.ndarray) -> np.ndarray:
        """Aux signals the model expects for (x, phi), rows matched, in original units."""
        xs = self.scale_x(np.atleast_2d(x))
        phis = self.scale_phi(np.atleast_2d(phi))
        if xs.shape[0] == 1 and phis.shape[0] > 1:
            xs = xs.expand(phis.shape[0], -1)
        scaled = self.predict_aux_scaled(xs, phis).double().numpy()
        return scaled * self.z_span.numpy() + self.z_low.numpy()

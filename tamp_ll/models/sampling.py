"""Few-step reverse diffusion: strided DDIM schedules and a float32 NumPy forward pass.

`reverse_schedule` turns a trained T-step DDPM into k reverse steps over the "trailing"
subsequence T, T - T/k, ..., of the training steps (Song et al. 2021; Lin et al. 2024 for the
spacing). Each step predicts the noise, clips the clean-params estimate to [-1, 1], and moves
to the previous kept step s:

    x_s = clean_coef * clip(x0_hat) + current_coef * x_t + std * z.

With eta = 1 this is the DDPM posterior q(x_s | x_t, x0) (for k = T exactly the T-step ancestral
step, coefficients computed by the same expressions from the same betas); with eta < 1 it is
DDIM with the noise re-derived from the clipped estimate, eta = 0 deterministic.

`NumpyDenoiser` runs the same pass on float32 NumPy buffers: the hidden layers' products go
through torch (MKL) on views of them, the rest is a handful of in-place NumPy operations per
step, and the first layer's x and t terms are summed once per pass. It can stack several models
of one shape (the specialized and generic model of a mixture call) into one pass. Noise comes
from each model's torch generator in the reference path's order, so both paths see the same
draws and agree to float tolerance.
"""

from __future__ import annotations

import math
import weakref
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, cast

import numpy as np
import torch
from torch import nn

if TYPE_CHECKING:
    from tamp_ll.models.bank import ModelBank
    from tamp_ll.models.diffusion import DiffusionModel

# The run-time sampling settings: read from the run's `model` config, never from a checkpoint.
SAMPLING_FIELDS = ("sampling_steps", "sampling_eta", "sampling_backend", "candidate_batch_size")
# Above this many rows NumPy's OpenBLAS threads its products (2**18 multiply-adds, e.g.
# 512 x 256 x 2), which on shared cores costs several times the product: torch does them.
NUMPY_PRODUCT_ROWS = 256


def sampling_timesteps(num_steps: int, k: int) -> list[int]:
    """The k training steps a strided reverse pass visits, T first: T - floor(i T / k)."""
    if not 1 <= k <= num_steps:
        raise ValueError(f"sampling steps must be in [1, {num_steps}], got {k}")
    return [num_steps - (i * num_steps) // k for i in range(k)]


@dataclass(frozen=True)
class ReverseStep:
    """One reverse step from training step t to the previous kept step `prev`."""

    t: int
    prev: int
    noise_scale: float  # sqrt(1 - a_t)
    signal_scale: float  # sqrt(a_t)
    clean_coef: float  # multiplies the clipped clean-params estimate
    current_coef: float  # multiplies x_t
    std: float  # of the fresh noise (0: no draw)


def reverse_schedule(
    alpha_bar: Sequence[float], betas: Sequence[float], k: int, eta: float
) -> tuple[ReverseStep, ...]:
    """The k steps of a strided pass; alpha_bar[0..T] with alpha_bar[0] = 1, betas[1..T]."""
    if not 0.0 <= eta <= 1.0:
        raise ValueError(f"sampling eta must be in [0, 1], got {eta}")
    num_steps = len(alpha_bar) - 1
    times = sampling_timesteps(num_steps, k)
    steps = []
    for t, prev in zip(times, [*times[1:], 0], strict=True):
        a_t, a_prev = alpha_bar[t], alpha_bar[prev]
        # The combined beta of the jump t -> prev; the trained beta itself for one step.
        beta = betas[t] if prev == t - 1 else 1.0 - a_t / a_prev
        if eta == 1.0:  # the DDPM posterior, written as the ancestral sampler always wrote it
            clean = math.sqrt(a_prev) * beta / (1 - a_t)
            current = math.sqrt(1 - beta) * (1 - a_prev) / (1 - a_t)
            std = math.sqrt(beta * (1 - a_prev) / (1 - a_t)) if prev > 0 else 0.0
        else:
            std = eta * math.sqrt(beta * (1 - a_prev) / (1 - a_t))
            current = math.sqrt(max(1 - a_prev - std * std, 0.0)) / math.sqrt(1 - a_t)
            clean = math.sqrt(a_prev) - current * math.sqrt(a_t)
        steps.append(ReverseStep(t, prev, math.sqrt(1 - a_t), math.sqrt(a_t), clean, current, std))
    return tuple(steps)


def model_schedule(model: DiffusionModel, k: int, eta: float) -> tuple[ReverseStep, ...]:
    """A model's reverse schedule (its alpha_bar and betas in float64)."""
    return reverse_schedule(
        model.alpha_bar.double().tolist(), model.betas.double().tolist(), k, eta
    )


def model_tensors(model: torch.nn.Module) -> list[torch.Tensor]:
    """Every parameter and buffer of a model (walking the modules costs ~50 us: done once)."""
    return [*model.parameters(), *model.buffers()]


def tensor_versions(tensors: Sequence[torch.Tensor]) -> tuple[int, ...]:
    """In-place modification counters of tensors: they change with every update."""
    # torch bumps `_version` on every in-place write (optimizer steps, load_state_dict, copy_).
    return tuple(t._version for t in tensors)


@dataclass(frozen=True)
class StepConstants:
    """One reverse step as the NumPy pass runs it (see `NumpyDenoiser.step_constants`)."""

    t: int
    head_w: np.ndarray  # (m, H, phi_dim): the noise head times noise_scale
    head_b: np.ndarray  # (m, 1, phi_dim)
    scale: float  # clean_coef / signal_scale
    limit: float
    current_coef: float
    std: float


def _as_tensor(array: np.ndarray) -> torch.Tensor:
    """A torch view of a float32 NumPy array (no copy)."""
    return torch.from_numpy(array)


class NumpyDenoiser:
    """float32 copies of one or more same-shaped diffusion models, for the reverse pass.

    Element-wise work runs in NumPy (about 1 us per operation against 3-5 us for a torch
    operation at these sizes); the hidden layers' matrix products run through torch's
    `baddbmm` on views of the same buffers (MKL, single-threaded under `torch_threads`;
    NumPy's OpenBLAS would start threads of its own at these sizes).
    """

    def __init__(self, models: Sequence[DiffusionModel]) -> None:
        first = models[0]
        self.num_models = len(models)
        self.phi_dim = first.phi_dim
        self.hidden_dim = first.config.hidden_dim
        # Weak references: a cached copy must never serve another model at a reused address.
        self.sources = [weakref.ref(m) for m in models]
        self.tensors = [model_tensors(m) for m in models]
        self.versions = [tensor_versions(t) for t in self.tensors]
        self.alpha_bar = first.alpha_bar.double().tolist()
        self.betas = first.betas.double().tolist()

        def stack(tensors: list[torch.Tensor]) -> np.ndarray:
            return np.ascontiguousarray(torch.stack(tensors).detach().numpy(), dtype=np.float32)

        with torch.no_grad():
            layers = [
                [cast(nn.Linear, m.trunk[i]) for i in range(0, len(m.trunk), 2)] for m in models
            ]
            splits = [
                lay[0].weight.split([m.x_dim, m.phi_dim, m.time_dim], dim=1)
                for m, lay in zip(models, layers, strict=True)
            ]
            self.w_x = stack([w.T for w, _, _ in splits])  # (m, x_dim, H)
            self.w_phi = stack([w.T for _, w, _ in splits])  # (m, phi_dim, H)
            self.b_first = stack([lay[0].bias[None, :] for lay in layers])  # (m, 1, H)
            self.time_terms = stack([m.time_terms() for m in models])  # (m, T + 1, H)
            self.hidden = [
                (
                    _as_tensor(stack([lay[j].weight.T for lay in layers])),  # (m, H, H)
                    _as_tensor(stack([lay[j].bias[None] for lay in layers])),  # (m, 1, H)
                )
                for j in range(1, len(layers[0]))
            ]
            self.noise_w = stack([m.noise_head.weight.T for m in models])
            self.noise_b = stack([m.noise_head.bias[None] for m in models])
            self.aux_w = stack([m.aux_head.weight.T for m in models])
            self.aux_b = stack([m.aux_head.bias[None] for m in models])

        def column(name: str) -> np.ndarray:
            return np.stack([getattr(m, name).numpy() for m in models])[:, None, :]

        self.x_low, self.x_span = column("x_low"), column("x_span")
        self.param_low, self.param_high = column("param_low"), column("param_high")
        self.z_low, self.z_span = column("z_low"), column("z_span")
        self._constants: dict[tuple[int, float], list[StepConstants]] = {}

    def is_current(self, models: Sequence[DiffusionModel]) -> bool:
        """Whether these are copies of exactly `models`, unchanged since they were taken."""
        if len(models) != len(self.sources):
            return False
        if any(ref() is not m for ref, m in zip(self.sources, models, strict=True)):
            return False
        return self.versions == [tensor_versions(t) for t in self.tensors]

    def scale_x(self, x: np.ndarray) -> np.ndarray:
        """(m, rows, x_dim) features -> float32 network inputs, as `DiffusionModel.scale_x`."""
        return ((np.asarray(x, dtype=float) - self.x_low) / self.x_span).astype(np.float32)

    def step_constants(self, k: int, eta: float) -> list[StepConstants]:
        """Per step of the k-step schedule: the constants of its update (cached).

        clean_coef * clip((phi - noise_scale * (h W + b)) / signal_scale, -1, 1) is computed
        as clip((phi - h (noise_scale W) - noise_scale b) * clean_coef / signal_scale,
        -clean_coef, clean_coef), valid as clean_coef > 0; the subtraction comes first, as
        in the reference, because at large t it cancels and 1 / signal_scale is large.
        """
        constants = self._constants.get((k, eta))
        if constants is None:
            constants = []
            for step in reverse_schedule(self.alpha_bar, self.betas, k, eta):
                if step.clean_coef <= 0:
                    raise ValueError(f"reverse step {step.t} has a non-positive clean_coef")
                constants.append(
                    StepConstants(
                        t=step.t,
                        head_w=(self.noise_w * step.noise_scale).astype(np.float32),
                        head_b=(self.noise_b * step.noise_scale).astype(np.float32),
                        scale=step.clean_coef / step.signal_scale,
                        limit=step.clean_coef,
                        current_coef=step.current_coef,
                        std=step.std,
                    )
                )
            self._constants[(k, eta)] = constants
        return constants

    def reverse(
        self,
        x: np.ndarray,
        num: int,
        k: int,
        eta: float,
        generators: Sequence[torch.Generator],
    ) -> tuple[np.ndarray, np.ndarray]:
        """`num` k-step draws per model: x (m, 1 or num, x_dim) -> (params in the box, aux).

        With one row of x (one state for every draw) the first layer's x and t terms are
        summed once per step and broadcast over the rows.
        """
        m = self.num_models
        steps = self.step_constants(k, eta)
        base = np.matmul(self.scale_x(x), self.w_x)
        base += self.b_first  # (m, rows, H)
        times = [c.t for c in steps] + [0]  # the aux head reads t = 0
        if base.shape[1] == 1:
            summed = base[:, None] + self.time_terms[:, times, None, :]  # (m, k + 1, 1, H)
            first_terms: list[tuple[np.ndarray, ...]] = [(summed[:, i],) for i in range(len(times))]
        else:
            first_terms = [(base, self.time_terms[:, t, None, :]) for t in times]
        buffers = [
            np.empty((m, num, self.hidden_dim), np.float32) for _ in range(len(self.hidden) + 1)
        ]
        views = [_as_tensor(b) for b in buffers]
        noise = np.empty((m, num, self.phi_dim), np.float32)
        noise_views = [_as_tensor(noise[j]) for j in range(m)]
        product: Callable[..., np.ndarray] = np.matmul
        if num > NUMPY_PRODUCT_ROWS:  # NumPy's BLAS would start threads: every product in torch

            def torch_product(
                a: np.ndarray, b: np.ndarray, out: np.ndarray | None = None
            ) -> np.ndarray:
                target = None if out is None else _as_tensor(out)
                left = _as_tensor(np.ascontiguousarray(a))
                return torch.bmm(left, _as_tensor(b), out=target).numpy()

            product = torch_product

        w_phi = _as_tensor(self.w_phi)

        def trunk(phi: np.ndarray, terms: tuple[np.ndarray, ...]) -> np.ndarray:
            h = buffers[0]
            if len(terms) == 1:  # one state: its first-layer terms broadcast over the rows
                torch.baddbmm(_as_tensor(terms[0]), _as_tensor(phi), w_phi, out=views[0])
            else:
                product(phi, self.w_phi, out=h)
                for term in terms:
                    h += term
            np.maximum(h, 0.0, out=h)
            for j, (weight, bias) in enumerate(self.hidden):
                torch.baddbmm(bias, views[j], weight, out=views[j + 1])
                np.maximum(buffers[j + 1], 0.0, out=buffers[j + 1])
            return buffers[-1]

        def draw_noise() -> np.ndarray:
            for generator, view in zip(generators, noise_views, strict=True):
                torch.randn(num, self.phi_dim, generator=generator, out=view)
            return noise

        phi = draw_noise().copy()
        for c, terms in zip(steps, first_terms, strict=False):
            # clean_coef * clipped clean estimate (see step_constants), then the step.
            update = product(trunk(phi, terms), c.head_w)
            update += c.head_b
            np.subtract(phi, update, out=update)
            update *= c.scale
            np.maximum(update, -c.limit, out=update)
            np.minimum(update, c.limit, out=update)
            phi *= c.current_coef
            phi += update
            if c.std > 0:
                noise = draw_noise()
                noise *= c.std
                phi += noise
        np.maximum(phi, -1.0, out=phi)
        np.minimum(phi, 1.0, out=phi)
        params = self.param_low + (phi.astype(np.float64) + 1.0) * 0.5 * (
            self.param_high - self.param_low
        )
        # The aux head at t = 0 on the clean params, as `DiffusionModel.predict_aux`.
        aux = product(trunk(phi, first_terms[-1]), self.aux_w)
        aux += self.aux_b
        return params, aux.astype(np.float64) * self.z_span + self.z_low


def stackable(models: Sequence[DiffusionModel]) -> bool:
    """Whether models share every shape and setting a joint pass needs."""

    def signature(model: DiffusionModel) -> tuple:
        cfg = model.config
        return (
            model.x_dim,
            model.phi_dim,
            model.z_dim,
            model.time_dim,
            cfg.hidden_dim,
            cfg.num_hidden_layers,
            cfg.num_diffusion_steps,
            cfg.cosine_s,
            cfg.beta_min,
            cfg.beta_max,
            cfg.reverse_steps,
            cfg.sampling_eta,
        )

    return len({signature(m) for m in models}) == 1


_DENOISERS: dict[tuple[int, ...], NumpyDenoiser] = {}
MAX_DENOISERS = 256  # cached copies of single models and pairs; a bank has a few dozen models


def joint_denoiser(models: Sequence[DiffusionModel]) -> NumpyDenoiser:
    """The (cached, kept current) NumPy copy of one model or a stack of same-shaped ones.

    Kept outside the models (they stay picklable); an entry only serves the very model
    objects it was taken from, and only while their weights are unchanged.
    """
    key = tuple(id(m) for m in models)
    denoiser = _DENOISERS.get(key)
    if denoiser is None or not denoiser.is_current(models):
        if len(_DENOISERS) >= MAX_DENOISERS:
            _DENOISERS.clear()
        denoiser = _DENOISERS[key] = NumpyDenoiser(models)
    return denoiser


def draw_candidates_jointly(
    models: Sequence[DiffusionModel],
    x: np.ndarray,
    num: int,
    generators: Sequence[torch.Generator],
) -> list[tuple[np.ndarray, np.ndarray]]:
    """`num` (params, predicted aux) per model at one state x, in one stacked NumPy pass.

    Every model's result equals its own `draw_candidates(x, num, generator)` to float
    tolerance; models that cannot be stacked are drawn one by one.
    """
    if len(models) == 1 or not stackable(models):
        return [m.draw_candidates(x, num, g) for m, g in zip(models, generators, strict=True)]
    config = models[0].config
    xs = np.broadcast_to(np.asarray(x, dtype=float), (len(models), 1, models[0].x_dim))
    denoiser = joint_denoiser(models)
    params, aux = denoiser.reverse(xs, num, config.reverse_steps, config.sampling_eta, generators)
    return [(params[i], aux[i]) for i in range(len(models))]


def sampling_settings(model_config: Mapping[str, Any]) -> dict[str, Any]:
    """The run-time sampling fields (`SAMPLING_FIELDS`) of a `model` config mapping."""
    return {name: model_config[name] for name in SAMPLING_FIELDS if name in model_config}


def apply_sampling_settings(bank: ModelBank, model_config: Mapping[str, Any]) -> dict[str, Any]:
    """Sample a bank's diffusion models with a run's settings, not the checkpoint's.

    The run's `model` config decides k, eta, the backend and the candidate batch size; the
    networks and every training setting stay as stored. The bank's own `model_config` is
    updated too, so `bank.state()` (what worker processes rebuild from) carries them.
    Returns the settings applied; an impossible combination (k above the checkpoint's T)
    raises ValueError naming the field.
    """
    settings = sampling_settings(model_config)
    merged = {**bank.model_config, **settings}
    config = type(bank.config).from_dict(merged)  # validated against the stored T
    for _, _, model in bank.models():
        set_sampling = getattr(model, "set_sampling", None)  # diffusion models only
        if set_sampling is not None:
            set_sampling(**settings)
    bank.model_config = merged
    bank.config = config
    return settings

"""The NSRT sampler baseline (Chitnis et al. 2022): Gaussian regressor + rejection classifier."""

from __future__ import annotations

import weakref
from dataclasses import dataclass
from typing import Any, cast

import numpy as np
import torch
from torch import nn

from tamp_ll.models.config import NSRTConfig, TrainerSettings
from tamp_ll.models.fitting import Batch, fit_module
from tamp_ll.models.sampling import tensor_versions
from tamp_ll.models.scaling import as_tensor, box_to_unit, fit_range, unit_to_box
from tamp_ll.models.warm_start import WarmStartedModule

# The first accepted proposal wins, so the classifier scores the first this many in-box
# proposals, and the rest only if it rejects them all: the choice of scoring them all at
# once, at a fraction of the cost when a trained regressor's first proposals pass.
FIRST_CHUNK = 8


@dataclass
class _SamplingState:
    """What `NSRTModel.sample` keeps between calls: its tensors, and its last regression."""

    regression_inputs: tuple[torch.Tensor, ...]  # the regressor's weights and the x scaling
    classifier_layers: tuple[tuple[torch.Tensor, torch.Tensor], ...]
    last_key: bytes = b""
    last_versions: tuple[int, ...] = ()
    last_answer: tuple[torch.Tensor, np.ndarray, np.ndarray] | None = None


# Kept outside the models, so that it never travels with one to another process.
_SAMPLING_STATES: weakref.WeakKeyDictionary[NSRTModel, _SamplingState] = weakref.WeakKeyDictionary()


def mlp_forward(
    layers: tuple[tuple[torch.Tensor, torch.Tensor], ...], inputs: torch.Tensor
) -> torch.Tensor:
    """An `mlp`'s output from its (weight, bias) pairs: the same ops without module calls."""
    hidden = inputs
    for weight, bias in layers[:-1]:
        hidden = torch.relu(nn.functional.linear(hidden, weight, bias))
    return nn.functional.linear(hidden, *layers[-1])


def mlp(inputs: int, outputs: int, hidden: int, layers: int) -> nn.Sequential:
    """ReLU MLP."""
    modules: list[nn.Module] = []
    width = inputs
    for _ in range(layers):
        modules += [nn.Linear(width, hidden), nn.ReLU()]
        width = hidden
    modules.append(nn.Linear(width, outputs))
    return nn.Sequential(*modules)


class GaussianRegressor(WarmStartedModule):
    """x -> mean and diagonal log-variance of scaled params, trained by Gaussian NLL."""

    def __init__(self, x_dim: int, phi_dim: int, config: NSRTConfig) -> None:
        super().__init__()
        self.config = config
        self.phi_dim = phi_dim
        self.net = mlp(x_dim, 2 * phi_dim, config.hidden_dim, config.num_hidden_layers)
        self.optimizer_state: dict[str, Any] | None = None

    def forward(self, x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """(mean, log variance)."""
        out = self.net(x)
        mean, log_var = out[:, : self.phi_dim], out[:, self.phi_dim :]
        return mean, log_var.clamp(min=self.config.min_log_variance, max=4.0)

    def part_loss(self, x: torch.Tensor, phi: torch.Tensor) -> torch.Tensor:
        """Gaussian negative log-likelihood of one minibatch."""
        mean, log_var = self(x)
        return 0.5 * (log_var + (phi - mean) ** 2 / log_var.exp()).sum(dim=1).mean()

    def training_step(self, batch: Batch, batch_idx: int) -> torch.Tensor:
        """Sum of the parts' losses."""
        return cast(torch.Tensor, sum(self.part_loss(*part) for part in batch))


class BinaryClassifier(WarmStartedModule):
    """(x, phi) -> logit of "this sample succeeds", class-balanced BCE."""

    pos_weight: torch.Tensor  # a buffer

    def __init__(self, input_dim: int, config: NSRTConfig, pos_weight: float = 1.0) -> None:
        super().__init__()
        self.config = config
        self.net = mlp(input_dim, 1, config.hidden_dim, config.num_hidden_layers)
        self.register_buffer("pos_weight", torch.tensor([pos_weight]))
        self.optimizer_state: dict[str, Any] | None = None

    def forward(self, inputs: torch.Tensor) -> torch.Tensor:
        """Logits (n,)."""
        return self.net(inputs)[:, 0]

    def part_loss(self, inputs: torch.Tensor, labels: torch.Tensor) -> torch.Tensor:
        """Weighted binary cross-entropy of one minibatch."""
        return nn.functional.binary_cross_entropy_with_logits(
            self(inputs), labels, pos_weight=self.pos_weight
        )

    def training_step(self, batch: Batch, batch_idx: int) -> torch.Tensor:
        """Sum of the parts' losses."""
        return cast(torch.Tensor, sum(self.part_loss(*part) for part in batch))


class NSRTModel(nn.Module):
    """Regressor proposals filtered by the classifier, by rejection within the box."""

    # Buffers (`register_buffer`), declared so that the type checker knows them as tensors.
    param_low: torch.Tensor
    param_high: torch.Tensor
    x_low: torch.Tensor
    x_span: torch.Tensor
    is_fitted: torch.Tensor
    has_classifier: torch.Tensor

    def __init__(
        self,
        x_dim: int,
        phi_dim: int,
        param_low: list[float],
        param_high: list[float],
        config: dict[str, Any] | None = None,
    ) -> None:
        super().__init__()
        self.init_args = {
            "x_dim": x_dim,
            "phi_dim": phi_dim,
            "param_low": list(param_low),
            "param_high": list(param_high),
            "config": dict(config or {}),
        }
        self.config = NSRTConfig.from_dict(config or {})
        self.regressor = GaussianRegressor(x_dim, phi_dim, self.config)
        self.classifier = BinaryClassifier(x_dim + phi_dim, self.config)
        self.register_buffer("param_low", torch.tensor(param_low, dtype=torch.float64))
        self.register_buffer("param_high", torch.tensor(param_high, dtype=torch.float64))
        self.register_buffer("x_low", torch.zeros(x_dim, dtype=torch.float64))
        self.register_buffer("x_span", torch.ones(x_dim, dtype=torch.float64))
        self.register_buffer("is_fitted", torch.zeros((), dtype=torch.bool))
        self.register_buffer("has_classifier", torch.zeros((), dtype=torch.bool))

    def scale_x(self, x: np.ndarray) -> torch.Tensor:
        """Features -> network input."""
        return as_tensor((np.atleast_2d(x) - self.x_low.numpy()) / self.x_span.numpy())

    def scale_phi(self, phi: np.ndarray) -> torch.Tensor:
        """Params in the box -> [-1, 1]."""
        return as_tensor(
            box_to_unit(np.atleast_2d(phi), self.param_low.numpy(), self.param_high.numpy())
        )

    def fit_ranges(self, x: np.ndarray) -> None:
        """Fit the input ranges (at the first fit, or when retraining)."""
        low, span = fit_range(x)
        self.x_low.copy_(torch.as_tensor(low))
        self.x_span.copy_(torch.as_tensor(span))

    def reset_optimizer(self) -> None:
        """Forget both networks' Adam moments (a fresh fit)."""
        self.regressor.optimizer_state = None
        self.classifier.optimizer_state = None

    def regressor_tensors(self, x: np.ndarray, phi: np.ndarray) -> tuple[torch.Tensor, ...]:
        """(scaled x, scaled phi) of successes."""
        return self.scale_x(x), self.scale_phi(phi)

    def classifier_tensors(
        self, x: np.ndarray, phi: np.ndarray, labels: np.ndarray
    ) -> tuple[torch.Tensor, ...]:
        """([scaled x, scaled phi], label) rows for the classifier."""
        inputs = torch.cat([self.scale_x(x), self.scale_phi(phi)], dim=1)
        return inputs, torch.as_tensor(np.asarray(labels, dtype=np.float32))

    def fit(
        self,
        regressor_data: Any,
        classifier_data: Any | None,
        epochs: tuple[int, int],
        seed: int,
        pos_weight: float,
        trainer: TrainerSettings | None = None,
    ) -> int:
        """Fit the regressor (and the classifier, given data); returns gradient steps."""
        steps = fit_module(self.regressor, regressor_data, epochs[0], seed, trainer)
        if classifier_data is not None:
            self.classifier.pos_weight.fill_(pos_weight)
            steps += fit_module(self.classifier, classifier_data, epochs[1], seed + 1, trainer)
            self.has_classifier.fill_(True)
        self.is_fitted.fill_(True)
        self.eval()
        return steps

    @torch.no_grad()
    def sample(self, x: np.ndarray, rng: np.random.Generator) -> tuple[np.ndarray, int]:
        """(params in the box, number of proposals drawn); the first accepted proposal wins.

        Proposals outside the box or rejected by the classifier are discarded; if all
        `max_rejection_tries` are rejected, the in-box proposal the classifier likes best is
        returned (or, if none lies in the box, the regressor's mean clipped into it). The
        proposals are only scored (the box, the classifier), never tested against the world,
        so however many were drawn the call is one sample (samplers/base.py, "What counts as
        a sample"); the number is a diagnostic.
        """
        tries = self.config.max_rejection_tries
        state = self.sampling_state()
        xs, mean, std = self.regression(x, state)
        proposals = mean + std * rng.standard_normal((tries, len(mean)))
        in_box = np.flatnonzero(np.all(np.abs(proposals) <= 1.0, axis=1))
        if in_box.size and not bool(self.has_classifier):  # no failed samples seen: accept
            return self.to_box(proposals[in_box[0]]), int(in_box[0]) + 1
        scores = np.full(tries, -1.0)
        for rows in (in_box[:FIRST_CHUNK], in_box[FIRST_CHUNK:]):
            if not rows.size:
                break
            inputs = torch.cat([xs.expand(rows.size, -1), as_tensor(proposals[rows])], dim=1)
            logits = mlp_forward(state.classifier_layers, inputs)[:, 0]
            scores[rows] = torch.sigmoid(logits).double().numpy()
            accepted = rows[scores[rows] >= 0.5]
            if accepted.size:
                return self.to_box(proposals[accepted[0]]), int(accepted[0]) + 1
        if in_box.size:  # every in-box proposal rejected: the one the classifier likes best
            return self.to_box(proposals[int(scores.argmax())]), tries
        return self.to_box(np.clip(mean, -1.0, 1.0)), tries

    def sampling_state(self) -> _SamplingState:
        """This model's `_SamplingState` (made at its first draw in this process)."""
        state = _SAMPLING_STATES.get(self)
        if state is None:
            linears = [m for m in self.classifier.net if isinstance(m, nn.Linear)]
            state = _SAMPLING_STATES[self] = _SamplingState(
                (*self.regressor.parameters(), self.x_low, self.x_span),
                tuple((m.weight, m.bias) for m in linears),
            )
        return state

    def regression(
        self, x: np.ndarray, state: _SamplingState
    ) -> tuple[torch.Tensor, np.ndarray, np.ndarray]:
        """(scaled x, proposal mean, proposal std) at features x, kept for the next call.

        The planner asks again from the same state until a step passes (up to M calls), so
        the last answer is reused while x and the weights are unchanged.
        """
        key = np.asarray(x, dtype=float).tobytes()
        versions = tensor_versions(state.regression_inputs)
        if key == state.last_key and versions == state.last_versions and state.last_answer:
            return state.last_answer
        xs = self.scale_x(x)
        mean, log_var = self.regressor(xs)
        answer = (xs, mean[0].double().numpy(), (0.5 * log_var[0]).exp().double().numpy())
        state.last_key, state.last_versions, state.last_answer = key, versions, answer
        return answer

    def to_box(self, unit_params: np.ndarray) -> np.ndarray:
        """Params in [-1, 1] -> the operator's box."""
        params = unit_to_box(unit_params, self.param_low.numpy(), self.param_high.numpy())
        return np.clip(params, self.param_low.numpy(), self.param_high.numpy())

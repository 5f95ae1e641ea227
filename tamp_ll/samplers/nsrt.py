"""The NSRT sampler baseline (Chitnis et al. 2022): Gaussian regressor + rejection classifier."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import lightning as L
import numpy as np
import torch
from torch import nn

from tamp_ll.core.settings import settings_from
from tamp_ll.learning.fitting import TrainerSettings, fit_module
from tamp_ll.samplers.scaling import as_tensor, box_to_unit, fit_range, unit_to_box


@dataclass(frozen=True)
class NSRTConfig:
    """Hyperparameters of the NSRT baseline (`sampler=nsrt`)."""

    hidden_dim: int = 256
    num_hidden_layers: int = 2
    learning_rate: float = 1e-3
    batch_size: int = 512
    regressor_epochs: int = 1000
    classifier_epochs: int = 300
    max_rejection_tries: int = 100
    max_negatives_per_positive: int = 4  # failed samples kept per success, at random
    min_log_variance: float = -10.0

    @classmethod
    def from_dict(cls, values: dict[str, Any]) -> NSRTConfig:
        """Build from a config mapping, naming any unknown or impossible value."""
        config = settings_from(cls, values, "nsrt")
        if config.max_rejection_tries <= 0:
            raise ValueError("nsrt max_rejection_tries must be positive")
        return config


def mlp(inputs: int, outputs: int, hidden: int, layers: int) -> nn.Sequential:
    """ReLU MLP."""
    modules: list[nn.Module] = []
    width = inputs
    for _ in range(layers):
        modules += [nn.Linear(width, hidden), nn.ReLU()]
        width = hidden
    modules.append(nn.Linear(width, outputs))
    return nn.Sequential(*modules)


class GaussianRegressor(L.LightningModule):
    """x -> mean and diagonal log-variance of scaled params, trained by Gaussian NLL."""

    def __init__(self, x_dim: int, phi_dim: int, config: NSRTConfig) -> None:
        super().__init__()
        self.config = config
        self.phi_dim = phi_dim
        self.net = mlp(x_dim, 2 * phi_dim, config.hidden_dim, config.num_hidden_layers)

    def forward(self, x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """(mean, log variance)."""
        out = self.net(x)
        mean, log_var = out[:, : self.phi_dim], out[:, self.phi_dim :]
        return mean, log_var.clamp(min=self.config.min_log_variance, max=4.0)

    def training_step(self, batch: tuple[torch.Tensor, ...], batch_idx: int) -> torch.Tensor:
        """Gaussian negative log-likelihood."""
        x, phi = batch
        mean, log_var = self(x)
        return 0.5 * (log_var + (phi - mean) ** 2 / log_var.exp()).sum(dim=1).mean()

    def configure_optimizers(self) -> torch.optim.Optimizer:
        """Adam."""
        return torch.optim.Adam(self.parameters(), lr=self.config.learning_rate)


class BinaryClassifier(L.LightningModule):
    """(x, phi) -> logit of "this sample succeeds", class-balanced BCE."""

    def __init__(self, input_dim: int, config: NSRTConfig, pos_weight: float = 1.0) -> None:
        super().__init__()
        self.config = config
        self.net = mlp(input_dim, 1, config.hidden_dim, config.num_hidden_layers)
        self.register_buffer("pos_weight", torch.tensor([pos_weight]))

    def forward(self, inputs: torch.Tensor) -> torch.Tensor:
        """Logits (n,)."""
        return self.net(inputs)[:, 0]

    def training_step(self, batch: tuple[torch.Tensor, ...], batch_idx: int) -> torch.Tensor:
        """Weighted binary cross-entropy."""
        inputs, labels = batch
        return nn.functional.binary_cross_entropy_with_logits(
            self(inputs), labels, pos_weight=self.pos_weight
        )

    def configure_optimizers(self) -> torch.optim.Optimizer:
        """Adam."""
        return torch.optim.Adam(self.parameters(), lr=self.config.learning_rate)


class NSRTSampler(nn.Module):
    """Regressor proposals filtered by the classifier, by rejection within the box."""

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

    def _scale_x(self, x: np.ndarray) -> torch.Tensor:
        return as_tensor((np.atleast_2d(x) - self.x_low.numpy()) / self.x_span.numpy())

    def _scale_phi(self, phi: np.ndarray) -> torch.Tensor:
        return as_tensor(
            box_to_unit(np.atleast_2d(phi), self.param_low.numpy(), self.param_high.numpy())
        )

    def fit_data(
        self,
        x_pos: np.ndarray,
        phi_pos: np.ndarray,
        x_neg: np.ndarray,
        phi_neg: np.ndarray,
        seed: int,
        trainer: TrainerSettings | None = None,
    ) -> None:
        """Regressor on successes; classifier on successes vs (subsampled) failed samples."""
        cfg = self.config
        if not bool(self.is_fitted):
            low, span = fit_range(np.concatenate([x_pos, x_neg]) if len(x_neg) else x_pos)
            self.x_low.copy_(torch.as_tensor(low))
            self.x_span.copy_(torch.as_tensor(span))
        rng = np.random.default_rng(seed)
        keep = min(len(x_neg), cfg.max_negatives_per_positive * len(x_pos))
        chosen = rng.choice(len(x_neg), size=keep, replace=False) if keep else np.array([], int)
        x_neg, phi_neg = x_neg[chosen], phi_neg[chosen]
        xs, phis = self._scale_x(x_pos), self._scale_phi(phi_pos)
        if cfg.regressor_epochs > 0:
            fit_module(
                self.regressor, (xs, phis), cfg.regressor_epochs, cfg.batch_size, seed, trainer
            )
        if keep and cfg.classifier_epochs > 0:
            inputs = torch.cat(
                [
                    torch.cat([xs, phis], dim=1),
                    torch.cat([self._scale_x(x_neg), self._scale_phi(phi_neg)], dim=1),
                ]
            )
            labels = torch.cat([torch.ones(len(x_pos)), torch.zeros(keep)])
            self.classifier.pos_weight.fill_(keep / len(x_pos))
            fit_module(
                self.classifier,
                (inputs, labels),
                cfg.classifier_epochs,
                cfg.batch_size,
                seed + 1,
                trainer,
            )
        self.has_classifier.fill_(bool(keep) and cfg.classifier_epochs > 0)
        self.is_fitted.fill_(True)
        self.eval()

    @torch.no_grad()
    def sample(self, x: np.ndarray, rng: np.random.Generator) -> tuple[np.ndarray, int]:
        """(params in the box, number of proposals drawn); the first accepted proposal wins.

        Proposals outside the box or rejected by the classifier are discarded; if all
        `max_rejection_tries` are rejected, the in-box proposal the classifier likes best is
        returned (or, if none lies in the box, the regressor's mean clipped into it).
        """
        tries = self.config.max_rejection_tries
        xs = self._scale_x(x)
        mean, log_var = self.regressor(xs)
        mean, std = mean[0].double().numpy(), (0.5 * log_var[0]).exp().double().numpy()
        proposals = mean + std * rng.standard_normal((tries, len(mean)))
        in_box = np.all(np.abs(proposals) <= 1.0, axis=1)
        inputs = torch.cat([xs.expand(tries, -1), as_tensor(proposals)], dim=1)
        if bool(self.has_classifier):
            scores = torch.sigmoid(self.classifier(inputs)).double().numpy()
        else:  # no failed samples seen yet: accept every in-box proposal
            scores = np.ones(tries)
        accepted = in_box & (scores >= 0.5)
        if accepted.any():
            first = int(np.argmax(accepted))
            chosen, drawn = proposals[first], first + 1
        elif in_box.any():
            chosen, drawn = proposals[np.where(in_box, scores, -1.0).argmax()], tries
        else:
            chosen, drawn = np.clip(mean, -1.0, 1.0), tries
        params = unit_to_box(chosen, self.param_low.numpy(), self.param_high.numpy())
        return np.clip(params, self.param_low.numpy(), self.param_high.numpy()), drawn

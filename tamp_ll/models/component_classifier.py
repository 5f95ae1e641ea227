"""The classifier ablation's network: which mixture component suits a state (from x alone)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import lightning as L
import numpy as np
import torch
from torch import nn

from tamp_ll.models.fitting import Batch, PreBatchedLoader, fit_module, seeded_init
from tamp_ll.models.scaling import as_tensor, fit_range


class ComponentClassifier(L.LightningModule):
    """MLP over scaled x with dropout; softmax over the component names it was fitted on."""

    # Buffers (`register_buffer`), declared so that the type checker knows them as tensors.
    x_low: torch.Tensor
    x_span: torch.Tensor

    def __init__(
        self, x_dim: int, components: list[str], hidden_dim: int, dropout: float, lr: float
    ) -> None:
        super().__init__()
        self.save_hyperparameters()
        self.components = list(components)
        self.lr = lr
        self.net = nn.Sequential(
            nn.Linear(x_dim, hidden_dim),
            nn.ReLU(),
            nn.Dropout(dropout),
            nn.Linear(hidden_dim, hidden_dim),
            nn.ReLU(),
            nn.Dropout(dropout),
            nn.Linear(hidden_dim, len(components)),
        )
        self.register_buffer("x_low", torch.zeros(x_dim, dtype=torch.float64))
        self.register_buffer("x_span", torch.ones(x_dim, dtype=torch.float64))

    def training_step(self, batch: Batch, batch_idx: int) -> torch.Tensor:
        """Cross-entropy of the component labels."""
        ((x, labels),) = batch
        return nn.functional.cross_entropy(self.net(x), labels)

    def configure_optimizers(self) -> torch.optim.Optimizer:
        """Adam."""
        return torch.optim.Adam(self.parameters(), lr=self.lr)

    def scale(self, x: np.ndarray) -> torch.Tensor:
        """Features -> network input."""
        return as_tensor((np.atleast_2d(x) - self.x_low.numpy()) / self.x_span.numpy())

    @torch.no_grad()
    def probabilities(self, x: np.ndarray) -> dict[str, float]:
        """Component -> probability for one state's features."""
        self.eval()
        p = torch.softmax(self.net(self.scale(x)), dim=1)[0].double().numpy()
        return dict(zip(self.components, p.tolist(), strict=True))

    def state(self) -> dict[str, Any]:
        """Constructor arguments and weights."""
        return {"init": dict(self.hparams), "weights": self.state_dict()}

    @classmethod
    def from_state(cls, state: dict[str, Any]) -> ComponentClassifier:
        """Rebuild from `state()`."""
        model = cls(**state["init"])
        model.load_state_dict(state["weights"])
        model.eval()
        return model


class _Data(L.LightningDataModule):
    def __init__(self, tensors: tuple[torch.Tensor, ...], batch_size: int, seed: int) -> None:
        super().__init__()
        self.loader = PreBatchedLoader(tensors, batch_size, seed)

    def train_dataloader(self) -> PreBatchedLoader:
        return self.loader


def fit_component_classifier(
    x: np.ndarray,
    sources: Sequence[str],
    hidden_dim: int = 256,
    dropout: float = 0.5,
    epochs: int = 100,
    batch_size: int = 32,
    learning_rate: float = 1e-3,
    seed: int = 0,
) -> ComponentClassifier:
    """Fit a classifier of `sources` (component names) from features `x` (seeded)."""
    components = sorted(set(sources))
    model = seeded_init(
        seed, ComponentClassifier, x.shape[1], components, hidden_dim, dropout, learning_rate
    )
    low, span = fit_range(x)
    model.x_low.copy_(torch.as_tensor(low))
    model.x_span.copy_(torch.as_tensor(span))
    labels = torch.as_tensor([components.index(s) for s in sources], dtype=torch.long)
    fit_module(model, _Data((model.scale(x), labels), batch_size, seed), epochs, seed)
    model.eval()
    return model

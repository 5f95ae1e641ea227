"""The Lightning module base whose Adam state survives between fits (warm starts)."""

from __future__ import annotations

from typing import Any

import lightning as L
import torch


class WarmStartedModule(L.LightningModule):
    """Adam (lr from `config.learning_rate`) continuing from the previous fit's state."""

    config: Any  # a settings dataclass with `learning_rate`
    optimizer_state: dict[str, Any] | None

    def configure_optimizers(self) -> torch.optim.Optimizer:
        """Adam with PyTorch defaults apart from the learning rate (its state carried over)."""
        optimizer = torch.optim.Adam(self.parameters(), lr=self.config.learning_rate)
        if self.optimizer_state is not None:
            optimizer.load_state_dict(self.optimizer_state)
        return optimizer

    def keep_optimizer_state(self, optimizer: torch.optim.Optimizer) -> None:
        """Keep Adam's moments for the next warm-started fit."""
        self.optimizer_state = optimizer.state_dict()

    def on_train_end(self) -> None:
        """Lightning's end of a fit: keep the optimizer state."""
        self.keep_optimizer_state(self.trainer.optimizers[0])

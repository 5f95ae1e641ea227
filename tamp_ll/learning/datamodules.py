"""The update strategies' data as Lightning DataModules of pre-batched in-memory tensors.

No per-sample DataLoader: a minibatch is a slice of shuffled tensors (a per-sample loader
doubles the step time on CPU).
"""

from __future__ import annotations

import lightning as L
import torch

from tamp_ll.models.fitting import BalancedLoader, PreBatchedLoader, Tensors


def concat(first: Tensors | None, second: Tensors) -> Tensors:
    """Row-wise concatenation of two tensor sets (the first may be None)."""
    if first is None:
        return second
    return tuple(torch.cat([a, b]) for a, b in zip(first, second, strict=True))


class PreBatchedDataModule(L.LightningDataModule):
    """One set of in-memory tensors, shuffled and sliced into minibatches every epoch."""

    def __init__(self, tensors: Tensors, batch_size: int, seed: int) -> None:
        super().__init__()
        self.loader = PreBatchedLoader(tensors, batch_size, seed)

    def train_dataloader(self) -> PreBatchedLoader:
        """The pre-batched loader."""
        return self.loader


class FinetuneDataModule(PreBatchedDataModule):
    """`finetune`: the new cycle's data only."""

    def __init__(self, new: Tensors, batch_size: int, seed: int) -> None:
        super().__init__(new, batch_size, seed)


class RetrainDataModule(PreBatchedDataModule):
    """`retrain` (and every fit from scratch): old and new data as one set."""

    def __init__(self, new: Tensors, old: Tensors | None, batch_size: int, seed: int) -> None:
        super().__init__(concat(old, new), batch_size, seed)


class ReplayDataModule(L.LightningDataModule):
    """`replay`: each step is one minibatch of old and one of new data, weighted 1:1
    (`joined`: the two as one minibatch, every row weighted the same)."""

    def __init__(
        self, new: Tensors, old: Tensors, batch_size: int, seed: int, joined: bool = False
    ) -> None:
        super().__init__()
        self.loader = BalancedLoader(old, new, batch_size, seed, joined)

    def train_dataloader(self) -> BalancedLoader:
        """The balanced (old, new) loader."""
        return self.loader

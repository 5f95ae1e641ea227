"""Update strategies of the lifelong stream as Lightning DataModules (config group `strategy`).

After each cycle every model whose key received new positives is updated from the data of
that cycle (*new*) and of the cycles before (*old*):

- `finetune`: from the previous weights and Adam state, on the new data only, `epochs`;
- `retrain`: fresh weights and optimizer, input ranges refitted, on old + new, `epochs`;
- `replay`: from the previous weights and Adam state, `replay_epochs`; every step sums the
  loss of one minibatch of new and one of old data (1:1 whatever their sizes;
  `replay_weighting=rows` weighs every row the same instead). A bounded
  `buffer_size` keeps a reservoir sample of the old data instead of all of it, run over the
  rows' stable ids in stream order, so that a row evicted once never returns.

A model that did not exist before is fitted from scratch (on old + new, `epochs`) under every
strategy. Every DataModule (learning/datamodules.py, imported only when an update runs, so
that a run that trains nothing never imports Lightning) yields pre-batched tensors.
"""

from __future__ import annotations

import zlib
from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np

if TYPE_CHECKING:  # torch and Lightning are imported when an update runs (datamodules.py)
    import lightning as L

    from tamp_ll.models.fitting import Tensors


def reservoir_slots(num_rows: int, capacity: int, seed: int, name: str) -> np.ndarray:
    """Which of `num_rows` rows (in stream order) a reservoir of `capacity` holds.

    Algorithm R with a generator seeded by (seed, name): a pure function of the row count,
    so a resumed run rebuilds exactly the buffer an uninterrupted one had, and the buffer of
    a longer stream only ever replaces rows of a shorter one's.
    """
    if num_rows <= capacity:
        return np.arange(num_rows)
    rng = np.random.default_rng([seed, zlib.crc32(name.encode())])
    slots = np.arange(capacity)
    draws = rng.integers(0, np.arange(capacity, num_rows) + 1)
    for row, slot in zip(range(capacity, num_rows), draws, strict=True):
        if slot < capacity:
            slots[slot] = row
    return np.sort(slots)


def reservoir_indices(ids: np.ndarray, capacity: int, seed: int, name: str) -> np.ndarray:
    """Positions of the rows a reservoir of `capacity` holds, the rows given by stable ids
    (one row of sortable integers each, e.g. `TransitionDataset.row_ids`).

    The reservoir runs over the ids in sorted (stream) order, not over the rows' positions:
    pooled data is stored by key, so a new key would otherwise shift the old rows.
    """
    stream = np.lexsort(ids.T[::-1]) if len(ids) else np.arange(0)
    return np.sort(stream[reservoir_slots(len(ids), capacity, seed, name)])


@dataclass(frozen=True)
class UpdateStrategy:
    """How a model that already exists is updated from a cycle's new and old data."""

    name: ClassVar[str] = ""
    warm_start: ClassVar[bool] = True  # keep weights and Adam state
    refit_ranges: ClassVar[bool] = False  # refit the input / target ranges (new models: always)
    uses_old: ClassVar[bool] = True  # reads the data of earlier cycles
    replay_length: ClassVar[bool] = False  # `replay_epochs` instead of `epochs`
    buffer_size: int | None = None

    def __post_init__(self) -> None:
        if self.buffer_size is not None and (
            not isinstance(self.buffer_size, int) or self.buffer_size <= 0
        ):
            raise ValueError(
                f"strategy.buffer_size must be a positive integer or null, got {self.buffer_size!r}"
            )

    def epochs(self, full: int, replay: int) -> int:
        """Epochs of an update of an existing model."""
        return replay if self.replay_length else full

    def old_rows(self, ids: np.ndarray, seed: int, name: str) -> np.ndarray:
        """Positions of the old rows (given by their stable ids) an update sees: all, or a
        reservoir sample."""
        if self.buffer_size is None:
            return np.arange(len(ids))
        return reservoir_indices(ids, self.buffer_size, seed, name)

    def datamodule(
        self, new: Tensors, old: Tensors | None, batch_size: int, seed: int
    ) -> L.LightningDataModule:
        """The data of one update of an existing model."""
        raise NotImplementedError

    @staticmethod
    def scratch_datamodule(
        new: Tensors, old: Tensors | None, batch_size: int, seed: int
    ) -> L.LightningDataModule:
        """The data of a fit from scratch: everything so far."""
        from tamp_ll.learning.datamodules import RetrainDataModule

        return RetrainDataModule(new, old, batch_size, seed)


@dataclass(frozen=True)
class FinetuneStrategy(UpdateStrategy):
    """Continue training on the new data only (forgets, as the paper shows)."""

    name: ClassVar[str] = "finetune"
    uses_old: ClassVar[bool] = False

    def datamodule(
        self, new: Tensors, old: Tensors | None, batch_size: int, seed: int
    ) -> L.LightningDataModule:
        """New data only."""
        from tamp_ll.learning.datamodules import FinetuneDataModule

        return FinetuneDataModule(new, batch_size, seed)


@dataclass(frozen=True)
class RetrainStrategy(UpdateStrategy):
    """Fresh weights on all data so far (the expensive upper bound)."""

    name: ClassVar[str] = "retrain"
    warm_start: ClassVar[bool] = False
    refit_ranges: ClassVar[bool] = True

    def datamodule(
        self, new: Tensors, old: Tensors | None, batch_size: int, seed: int
    ) -> L.LightningDataModule:
        """Old and new data as one set."""
        from tamp_ll.learning.datamodules import RetrainDataModule

        return RetrainDataModule(new, old, batch_size, seed)


# strategy.replay_weighting: `parts` (the paper's: each step's old and new minibatch losses
# summed 1:1, so a cycle's new rows outweigh each old row by old / new) or `rows` (the same
# rows as one minibatch, every row weighted the same, as the union of the data would be).
REPLAY_WEIGHTINGS = ("parts", "rows")


@dataclass(frozen=True)
class ReplayStrategy(UpdateStrategy):
    """Continue training on balanced old / new minibatches (the paper's best)."""

    name: ClassVar[str] = "replay"
    replay_length: ClassVar[bool] = True
    replay_weighting: str = "parts"

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.replay_weighting not in REPLAY_WEIGHTINGS:
            raise ValueError(
                f"strategy.replay_weighting must be one of {', '.join(REPLAY_WEIGHTINGS)}, "
                f"got {self.replay_weighting!r}"
            )

    def datamodule(
        self, new: Tensors, old: Tensors | None, batch_size: int, seed: int
    ) -> L.LightningDataModule:
        """Balanced (old, new) minibatches; new data alone while there is no old data."""
        from tamp_ll.learning.datamodules import FinetuneDataModule, ReplayDataModule

        if old is None or old[0].shape[0] == 0:
            return FinetuneDataModule(new, batch_size, seed)
        return ReplayDataModule(new, old, batch_size, seed, self.replay_weighting == "rows")

"""Fitting LightningModules on pre-batched in-memory tensors with a `lightning.Trainer`.

A batch is always a tuple of *parts*, each a tuple of tensors: one part for a plain pass over
one dataset, two (old, new) for a replay step whose loss sums both parts. Slicing whole
tensors avoids a per-sample DataLoader, which doubles the step time on a CPU.
"""

from __future__ import annotations

import logging
import os
import signal
import warnings
from collections.abc import Callable, Iterator, Sequence
from typing import Any, TypeVar

import torch

from tamp_ll.models.config import TrainerSettings

ModuleT = TypeVar("ModuleT", bound=torch.nn.Module)
INTERRUPT_ENV = "TAMP_LL_INTERRUPT"  # test hook: `fit` sends this process SIGINT in a fit
Tensors = tuple[torch.Tensor, ...]
Batch = tuple[Tensors, ...]


class InterruptedFit(KeyboardInterrupt):
    """Ctrl-C or SIGTERM while a model was being fitted."""


def check_rows(tensors: Sequence[torch.Tensor]) -> int:
    """The common number of rows of `tensors` (an error if they disagree or are empty)."""
    sizes = {t.shape[0] for t in tensors}
    if len(sizes) != 1:
        raise ValueError(f"tensors disagree on the number of rows: {sorted(sizes)}")
    (rows,) = sizes
    if rows == 0:
        raise ValueError("cannot fit on an empty dataset")
    return rows


class PreBatchedLoader:
    """Shuffled mini-batches of one tensor set; one batch when there are fewer rows."""

    def __init__(self, tensors: Tensors, batch_size: int, seed: int) -> None:
        self.num_rows = check_rows(tensors)
        self.tensors = tensors
        self.batch_size = max(1, min(batch_size, self.num_rows))
        self.generator = torch.Generator().manual_seed(seed)

    def __len__(self) -> int:
        return -(-self.num_rows // self.batch_size)

    def batches(self) -> Iterator[Tensors]:
        """One epoch of batches of this set alone."""
        order = torch.randperm(self.num_rows, generator=self.generator)
        for start in range(0, self.num_rows, self.batch_size):
            index = order[start : start + self.batch_size]
            yield tuple(t[index] for t in self.tensors)

    def __iter__(self) -> Iterator[Batch]:
        for part in self.batches():
            yield (part,)


def balanced_batch_sizes(num_a: int, num_b: int, batch_size: int) -> tuple[int, int]:
    """Batch sizes for two sets so both give the same number of batches per epoch.

    The larger set gets `batch_size`, the smaller `batch_size * min / max` (the larger one's
    batch doubles until the smaller one's is at least 1), so every step weighs both sets 1:1
    whatever their sizes.
    """
    large, small = max(num_a, num_b), min(num_a, num_b)
    big = batch_size
    while big * small // large < 1:
        big *= 2
    big = min(big, large)
    little = max(1, min(small, big * small // large))
    return (big, little) if num_a >= num_b else (little, big)


class BalancedLoader:
    """Each step yields one minibatch of each of two sets: (old part, new part)."""

    def __init__(self, old: Tensors, new: Tensors, batch_size: int, seed: int) -> None:
        old_size, new_size = balanced_batch_sizes(check_rows(old), check_rows(new), batch_size)
        self.old = PreBatchedLoader(old, old_size, seed)
        self.new = PreBatchedLoader(new, new_size, seed + 1)

    def __len__(self) -> int:
        return max(len(self.old), len(self.new))

    def __iter__(self) -> Iterator[Batch]:
        old_batches, new_batches = self.old.batches(), self.new.batches()
        for _ in range(len(self)):
            old_part = next(old_batches, None)
            if old_part is None:  # the shorter set starts another pass
                old_batches = self.old.batches()
                old_part = next(old_batches)
            new_part = next(new_batches, None)
            if new_part is None:
                new_batches = self.new.batches()
                new_part = next(new_batches)
            yield (old_part, new_part)


def seeded_init(seed: int, build: Callable[..., ModuleT], *args: Any, **kwargs: Any) -> ModuleT:
    """`build(*args, **kwargs)` with weight initialization drawn from `seed`, not call order."""
    with torch.random.fork_rng():
        torch.manual_seed(seed)
        return build(*args, **kwargs)


def _quiet_lightning() -> None:
    # Lightning reports devices and data-loader advice on every fit; keep the run log readable.
    for name in ("lightning.pytorch", "lightning.fabric", "pytorch_lightning"):
        logging.getLogger(name).setLevel(logging.ERROR)
    warnings.filterwarnings("ignore", message=r".*does not have many workers.*")
    warnings.filterwarnings("ignore", message=r".*LeafSpec.*")
    warnings.filterwarnings("ignore", message=r".*number of training batches.*")


def fit_module(
    module: torch.nn.Module,
    datamodule: Any,
    epochs: int,
    seed: int,
    trainer: TrainerSettings | None = None,
) -> int:
    """Run `epochs` passes of a fresh `lightning.Trainer` over a DataModule; returns steps.

    Lightning turns Ctrl-C into `exit(1)`; that is raised again here as `InterruptedFit`, so
    experiments can save what they have and report the interruption.
    """
    import lightning as L

    if os.environ.get(INTERRUPT_ENV) == "fit":  # test hook: Ctrl-C while a model fits
        os.kill(os.getpid(), signal.SIGINT)
    _quiet_lightning()
    settings = trainer or TrainerSettings()
    torch.manual_seed(seed)
    fitter = L.Trainer(
        max_epochs=epochs,
        accelerator=settings.accelerator,
        devices=settings.devices,
        precision=settings.precision,
        logger=False,
        enable_checkpointing=False,
        enable_progress_bar=False,
        enable_model_summary=False,
        num_sanity_val_steps=0,
        log_every_n_steps=1_000_000,
    )
    try:
        fitter.fit(module, datamodule=datamodule)
    except SystemExit as exc:
        raise InterruptedFit("interrupted while fitting a model") from exc
    if fitter.interrupted:
        raise InterruptedFit("interrupted while fitting a model")
    return int(fitter.global_step)

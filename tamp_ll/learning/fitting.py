"""Fitting LightningModules on pre-batched in-memory tensors with a `lightning.Trainer`."""

from __future__ import annotations

import logging
import warnings
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any, TypeVar

import torch

ModuleT = TypeVar("ModuleT", bound=torch.nn.Module)


@dataclass(frozen=True)
class TrainerSettings:
    """The `trainer` config group: where and how models are fitted."""

    accelerator: str = "cpu"
    devices: int = 1
    precision: str = "32-true"

    def __post_init__(self) -> None:
        if self.accelerator in ("gpu", "cuda") and not torch.cuda.is_available():
            raise ValueError("trainer=gpu needs CUDA, but torch.cuda.is_available() is False")


class PreBatchedLoader:
    """Yields shuffled mini-batches of in-memory tensors; one batch when there are fewer rows.

    Slicing whole tensors avoids a per-sample DataLoader, which doubles the step time on CPU.
    """

    def __init__(self, tensors: tuple[torch.Tensor, ...], batch_size: int, seed: int) -> None:
        sizes = {t.shape[0] for t in tensors}
        if len(sizes) != 1:
            raise ValueError(f"tensors disagree on the number of rows: {sorted(sizes)}")
        (self.num_rows,) = sizes
        if self.num_rows == 0:
            raise ValueError("cannot fit on an empty dataset")
        self.tensors = tensors
        self.batch_size = max(1, min(batch_size, self.num_rows))
        self.generator = torch.Generator().manual_seed(seed)

    def __len__(self) -> int:
        return -(-self.num_rows // self.batch_size)

    def __iter__(self) -> Iterator[tuple[torch.Tensor, ...]]:
        order = torch.randperm(self.num_rows, generator=self.generator)
        for start in range(0, self.num_rows, self.batch_size):
            index = order[start : start + self.batch_size]
            yield tuple(t[index] for t in self.tensors)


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
    tensors: tuple[torch.Tensor, ...],
    epochs: int,
    batch_size: int,
    seed: int,
    trainer: TrainerSettings | None = None,
) -> None:
    """Run `epochs` passes of a fresh `lightning.Trainer` over the tensors (seeded)."""
    import lightning as L

    _quiet_lightning()
    settings = trainer or TrainerSettings()
    torch.manual_seed(seed)
    loader = PreBatchedLoader(tensors, batch_size, seed)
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
        log_every_n_steps=max(1, len(loader)),
    )
    fitter.fit(module, train_dataloaders=loader)

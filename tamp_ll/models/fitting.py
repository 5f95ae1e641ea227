"""Fitting LightningModules on pre-batched in-memory tensors with a `lightning.Trainer`.

A batch is always a tuple of *parts*, each a tuple of tensors: one part for a plain pass over
one dataset, two (old, new) for a replay step whose loss sums both parts. Slicing whole
tensors avoids a per-sample DataLoader, which doubles the step time on a CPU.

Inside `recording_losses()` every fit also records its mean training loss per epoch (the loss
each step optimizes, both parts summed under replay), the same under both loops. The step
losses are summed on their device and read back once per fit: a per-step `.item()` or
`self.log` would cost a host sync, or Lightning's logging machinery, at every step.

Given a `Holdout` (`model.holdout_fraction` > 0), a fit also scores its held-out rows after
every epoch, with the same step draws and noise each time (a fixed seed, outside the
training generator, so the weights are those of a fit that scores nothing), records that
curve after the training one, and with a patience stops once that many epochs passed
without a better held-out loss, keeping the best epoch's weights.
"""

from __future__ import annotations

import contextlib
import logging
import os
import signal
import warnings
from collections.abc import Callable, Iterator, Sequence
from contextvars import ContextVar
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, TypeVar, cast

import torch

from tamp_ll.core import interrupts
from tamp_ll.models.batching import (
    balanced_batch_sizes,
    balanced_steps,
    batch_size_for,
    steps_per_epoch,
)
from tamp_ll.models.config import TrainerSettings

if TYPE_CHECKING:  # Lightning is imported when a model is fitted
    import lightning as L

ModuleT = TypeVar("ModuleT", bound=torch.nn.Module)
INTERRUPT_ENV = "TAMP_LL_INTERRUPT"  # test hook: `fit` sends this process SIGINT in a fit
Tensors = tuple[torch.Tensor, ...]
Batch = tuple[Tensors, ...]
# The curves of the fits inside `recording_losses()` (None outside: nothing is recorded).
_CURVES: ContextVar[list[list[float]] | None] = ContextVar("fit_curves", default=None)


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
        self.batch_size = batch_size_for(self.num_rows, batch_size)
        self.generator = torch.Generator().manual_seed(seed)

    def __len__(self) -> int:
        return steps_per_epoch(self.num_rows, self.batch_size)

    def batches(self) -> Iterator[Tensors]:
        """One epoch of batches of this set alone."""
        order = torch.randperm(self.num_rows, generator=self.generator)
        for start in range(0, self.num_rows, self.batch_size):
            index = order[start : start + self.batch_size]
            yield tuple(t[index] for t in self.tensors)

    def __iter__(self) -> Iterator[Batch]:
        for part in self.batches():
            yield (part,)


class BalancedLoader:
    """Each step yields one minibatch of each of two sets: (old part, new part); `joined`,
    the same rows as one part (old then new), so that every row weighs the same in the loss."""

    def __init__(
        self, old: Tensors, new: Tensors, batch_size: int, seed: int, joined: bool = False
    ) -> None:
        self.joined = joined
        num_old, num_new = check_rows(old), check_rows(new)
        old_size, new_size = balanced_batch_sizes(num_old, num_new, batch_size)
        self.old = PreBatchedLoader(old, old_size, seed)
        self.new = PreBatchedLoader(new, new_size, seed + 1)
        self.steps, _ = balanced_steps(num_old, num_new, batch_size)

    def __len__(self) -> int:
        return self.steps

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
            if self.joined:
                yield (tuple(torch.cat(pair) for pair in zip(old_part, new_part, strict=True)),)
            else:
                yield (old_part, new_part)


class EpochLosses:
    """A fit's step losses summed on their device, one mean per epoch, read back once."""

    def __init__(self) -> None:
        self.total: torch.Tensor | None = None  # this epoch's sum so far
        self.steps = 0  # this epoch's steps so far
        self.means: list[torch.Tensor] = []  # one 0-d tensor per finished epoch

    def add(self, loss: torch.Tensor) -> None:
        """One step's loss (no host sync: an in-place add on the loss's device)."""
        loss = loss.detach()
        if self.total is None:
            # float64 sums, where the device has them, so long epochs lose no precision
            dtype = torch.float32 if loss.device.type == "mps" else torch.float64
            self.total = torch.zeros((), dtype=dtype, device=loss.device)
        self.total.add_(loss)
        self.steps += 1

    def end_epoch(self) -> None:
        """Close the epoch: its mean loss (still on the device)."""
        if self.total is not None and self.steps:
            self.means.append(self.total / self.steps)
        self.total, self.steps = None, 0

    def curve(self) -> list[float]:
        """The epochs' mean losses as floats (the one host transfer of the fit)."""
        return torch.stack(self.means).tolist() if self.means else []


@dataclass(frozen=True)
class Holdout:
    """A fit's held-out rows (one tensor set, as a training part) and its patience (None:
    the held-out loss is recorded, every epoch runs)."""

    tensors: Tensors
    seed: int
    patience: int | None = None


HOLDOUT_CHUNK = 4096  # held-out rows scored per forward pass (bounds the memory)


def holdout_loss(module: torch.nn.Module, holdout: Holdout) -> float:
    """The mean training loss over the held-out rows, at fixed step draws and noise."""
    rows = check_rows(holdout.tensors)
    total = 0.0
    with torch.no_grad(), torch.random.fork_rng(devices=[]):
        torch.manual_seed(holdout.seed)
        for start in range(0, rows, HOLDOUT_CHUNK):
            part = tuple(t[start : start + HOLDOUT_CHUNK] for t in holdout.tensors)
            loss = module.training_step((part,), 0)  # type: ignore[operator]
            total += float(loss) * part[0].shape[0]
    return total / rows


class HoldoutTracker:
    """Scores the held-out rows after each epoch; says when to stop; keeps the best weights."""

    def __init__(self, module: torch.nn.Module, holdout: Holdout) -> None:
        self.module, self.holdout = module, holdout
        self.curve: list[float] = []
        self.best_epoch = -1
        self.best_state: dict[str, torch.Tensor] | None = None

    def after_epoch(self) -> bool:
        """Score this epoch; True when the patience has run out."""
        loss = holdout_loss(self.module, self.holdout)
        self.curve.append(loss)
        epoch = len(self.curve) - 1
        if self.best_epoch < 0 or loss < self.curve[self.best_epoch]:
            self.best_epoch = epoch
            if self.holdout.patience is not None:
                state = self.module.state_dict()
                self.best_state = {k: v.detach().clone() for k, v in state.items()}
        patience = self.holdout.patience
        return patience is not None and epoch - self.best_epoch >= patience

    def finish(self) -> None:
        """With a patience: back to the best epoch's weights."""
        if self.best_state is not None:
            self.module.load_state_dict(self.best_state)


@contextlib.contextmanager
def recording_losses() -> Iterator[list[list[float]]]:
    """Inside: each `fit_module` call appends its per-epoch mean training losses (in order)."""
    curves: list[list[float]] = []
    token = _CURVES.set(curves)
    try:
        yield curves
    finally:
        _CURVES.reset(token)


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
    module: L.LightningModule,
    datamodule: Any,
    epochs: int,
    seed: int,
    trainer: TrainerSettings | None = None,
    holdout: Holdout | None = None,
) -> int:
    """Run `epochs` passes over a DataModule (fewer where a `holdout`'s patience stops it);
    returns steps.

    `trainer.loop` picks a fresh `lightning.Trainer` or the bare loop of the same steps.
    Inside `recording_losses()` the fit's per-epoch mean losses are appended there (the
    weights are the same with or without), then the held-out curve if there is one.
    Lightning turns Ctrl-C into `exit(1)`; that is raised again here as `InterruptedFit`, so
    experiments can save what they have and report the interruption.
    """
    if os.environ.get(INTERRUPT_ENV) == "fit":  # test hook: Ctrl-C while a model fits
        os.kill(os.getpid(), signal.SIGINT)
    settings = trainer or TrainerSettings()
    curves = _CURVES.get()
    losses = EpochLosses() if curves is not None else None
    tracker = HoldoutTracker(module, holdout) if holdout is not None else None
    torch.manual_seed(seed)
    if settings.loop == "plain":
        steps = _plain_fit(module, datamodule, epochs, settings.precision, losses, tracker)
    else:
        steps = _lightning_fit(module, datamodule, epochs, settings, losses, tracker)
    if tracker is not None:
        tracker.finish()
    if curves is not None and losses is not None:
        curves.append(losses.curve())
        if tracker is not None:
            curves.append(tracker.curve)
    return steps


def _lightning_fit(
    module: L.LightningModule,
    datamodule: Any,
    epochs: int,
    settings: TrainerSettings,
    losses: EpochLosses | None,
    tracker: HoldoutTracker | None = None,
) -> int:
    """`epochs` passes with a fresh `lightning.Trainer`; returns steps."""
    _quiet_lightning()
    import lightning as L

    fitter = L.Trainer(
        max_epochs=epochs,
        accelerator=settings.accelerator,
        devices=settings.devices,
        precision=cast(Any, settings.precision),  # one of Lightning's, checked in TrainerSettings
        logger=False,
        enable_checkpointing=False,
        enable_progress_bar=False,
        enable_model_summary=False,
        num_sanity_val_steps=0,
        log_every_n_steps=1_000_000,
        callbacks=[_step_callback(losses, tracker)],
    )
    try:
        fitter.fit(module, datamodule=datamodule)
    except SystemExit as exc:
        raise InterruptedFit("interrupted while fitting a model") from exc
    if fitter.interrupted:
        raise InterruptedFit("interrupted while fitting a model")
    return int(fitter.global_step)


def _autocast(precision: str) -> Any:
    """The forward pass's autocast context for a plain-loop precision (Lightning's own:
    without the cast cache, which changes the weights' last bits)."""
    if precision == "bf16-mixed":
        return torch.autocast("cpu", dtype=torch.bfloat16, cache_enabled=False)
    return contextlib.nullcontext()


def _step_callback(losses: EpochLosses | None, tracker: HoldoutTracker | None = None) -> L.Callback:
    """A Lightning callback that raises a pending Ctrl-C after every step (core/interrupts),
    given `losses` adds each step's loss there, and given `tracker` scores the held-out
    rows after every epoch (stopping the fit when its patience runs out)."""
    import lightning as L

    class StepHooks(L.Callback):
        def on_train_batch_end(
            self,
            trainer: L.Trainer,
            module: L.LightningModule,
            outputs: Any,
            batch: Any,
            batch_idx: int,
        ) -> None:
            if losses is not None:
                # Lightning's own detached copy of what `training_step` returned
                losses.add(outputs["loss"])
            interrupts.check()

        def on_train_epoch_end(self, trainer: L.Trainer, *args: Any, **kwargs: Any) -> None:
            if losses is not None:
                losses.end_epoch()
            if tracker is not None and tracker.after_epoch():
                trainer.should_stop = True

    return StepHooks()


def _plain_fit(
    module: L.LightningModule,
    datamodule: Any,
    epochs: int,
    precision: str = "32-true",
    losses: EpochLosses | None = None,
    tracker: HoldoutTracker | None = None,
) -> int:
    """Lightning's automatic optimization, step for step, in a bare loop; returns steps.

    Same order of work as a CPU `lightning.Trainer` (a `training_step`, `zero_grad`,
    `backward`, the optimizer's step; one pass of the loader per epoch), so the same torch
    random draws and the same weights, bit for bit (tests/models/test_fitting.py); at
    `bf16-mixed` the training step runs under CPU bf16 autocast, as Lightning's plugin does.
    """
    module.train()
    optimizer = cast(torch.optim.Optimizer, module.configure_optimizers())
    loader = datamodule.train_dataloader()
    steps = 0
    try:
        for _ in range(epochs):
            for batch_index, batch in enumerate(loader):
                with _autocast(precision):
                    loss = cast(torch.Tensor, module.training_step(batch, batch_index))
                optimizer.zero_grad(set_to_none=True)
                loss.backward()
                optimizer.step()
                steps += 1
                if losses is not None:
                    losses.add(loss)
                interrupts.check()  # a safe point: a pending Ctrl-C lands here
            if losses is not None:
                losses.end_epoch()
            if tracker is not None and tracker.after_epoch():
                break
    except KeyboardInterrupt as exc:
        raise InterruptedFit("interrupted while fitting a model") from exc
    keep = getattr(module, "keep_optimizer_state", None)
    if keep is not None:
        keep(optimizer)
    return steps

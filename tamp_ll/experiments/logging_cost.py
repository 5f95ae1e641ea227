"""What recording and logging a fit's per-epoch losses costs (issue 34), for `make bench`.

`fit_logging_cost` fits one benchmark-sized diffusion model (the books NavigateTo shape of
`experiment=benchmark`, batch 512) for a number of epochs, alternately without recording
and with its losses recorded and written to a CSV logger, and compares the best times.
"""

from __future__ import annotations

import copy
import tempfile
import time
from typing import Any

import numpy as np

from tamp_ll.experiments.benchmark.base import NAVIGATE_SHAPE

# The books NavigateTo shape of `experiment=benchmark`'s timed fit, and its training batch.
X_DIM, PHI_DIM, Z_DIM = NAVIGATE_SHAPE["x_dim"], NAVIGATE_SHAPE["phi_dim"], NAVIGATE_SHAPE["z_dim"]
BATCH_SIZE = 512


def fit_logging_cost(
    epochs: int = 25,
    loop: str = "lightning",
    batches_per_epoch: int = 8,
    repeats: int = 5,
    model_config: dict[str, Any] | None = None,
    logger: str = "csv",
) -> dict[str, float]:
    """Best-of-`repeats` seconds of an `epochs` fit without and with the loss curve (recorded
    in the fit, then written to `logger`: csv, or wandb offline); `ratio` is the second over
    the first (1.0: free), and `isolated_ratio` the same with the recording's work timed on
    its own."""
    from tamp_ll.learning.datamodules import RetrainDataModule
    from tamp_ll.models.config import TrainerSettings
    from tamp_ll.models.diffusion import DiffusionModel
    from tamp_ll.models.fitting import recording_losses, seeded_init

    rng = np.random.default_rng(0)
    rows = BATCH_SIZE * batches_per_epoch
    x, z = rng.uniform(0, 1, (rows, X_DIM)), rng.uniform(0, 1, (rows, Z_DIM))
    phi = rng.uniform(-1, 1, (rows, PHI_DIM))
    low, high = [-1.0] * PHI_DIM, [1.0] * PHI_DIM
    model = seeded_init(0, DiffusionModel, X_DIM, PHI_DIM, Z_DIM, low, high, model_config)
    model.fit_ranges(x, z)
    tensors = model.training_tensors(x, phi, z)
    trainer = TrainerSettings(loop=loop)

    def fit(record: bool) -> tuple[float, float, int]:
        fresh = copy.deepcopy(model)  # every fit starts from the same weights
        data = RetrainDataModule(tensors, None, BATCH_SIZE, 0)
        start = time.perf_counter()
        if not record:
            steps = fresh.fit(data, epochs, 0, trainer)
            return time.perf_counter() - start, 0.0, steps
        with recording_losses() as curves:
            steps = fresh.fit(data, epochs, 0, trainer)
        fit_s = time.perf_counter() - start
        return fit_s, _logging_seconds(logger, curves[0]), steps

    fit(True)  # warm-up: imports and first-call allocations
    plain, recorded = [], []
    for _ in range(repeats):  # interleaved, so drifting machine load hits both alike
        plain.append(fit(False))
        recorded.append(fit(True))
    fit_s = min(t for t, _, _ in plain)
    recorded_s, log_s = min(t for t, _, _ in recorded), min(t for _, t, _ in recorded)
    steps = plain[0][2]
    # The recording's own work, timed alone: on a loaded machine the two fits' difference
    # is mostly noise, this is not.
    record_s = _recording_seconds(epochs, batches_per_epoch)
    return {
        "epochs": float(epochs),
        "steps": float(steps),
        "fit_s": fit_s,
        "recorded_fit_s": recorded_s,
        "log_s": log_s,
        "ratio": (recorded_s + log_s) / fit_s,
        "record_us_per_step": 1e6 * record_s / steps,
        "isolated_ratio": (fit_s + record_s + log_s) / fit_s,
    }


def _logging_seconds(logger: str, losses: list[float]) -> float:
    """Seconds of writing one fit's curve to a fresh logger (its start-up not counted)."""
    import os

    from tamp_ll.experiments.loggers import RunLogger, csv_logger, wandb_logger

    saved = {k: os.environ.get(k) for k in ("WANDB_MODE", "WANDB_SILENT")}
    with tempfile.TemporaryDirectory() as folder:
        try:
            run = RunLogger(wandb_logger(folder) if logger == "wandb" else csv_logger(folder))
            run.log_config({"benchmark": "fit_logging_cost"})  # starts the run (wandb.init)
            start = time.perf_counter()
            run.log_fits([("specialized:NavigateTo[robot,book]", {"loss": losses})], cycle=0)
            run.backend.save()  # what log_fits left buffered reaches the disk
            seconds = time.perf_counter() - start
            run.finish()
        finally:  # wandb_logger sets these for the process
            for key, value in saved.items():
                if value is None:
                    os.environ.pop(key, None)
                else:
                    os.environ[key] = value
    return seconds


def _recording_seconds(epochs: int, batches_per_epoch: int) -> float:
    """Best-of-5 seconds of `EpochLosses` taking a fit's step losses and reading them back."""
    import torch

    from tamp_ll.models.fitting import EpochLosses

    loss = torch.tensor(1.25)
    best = float("inf")
    for _ in range(5):
        start = time.perf_counter()
        losses = EpochLosses()
        for _ in range(epochs):
            for _ in range(batches_per_epoch):
                losses.add(loss)
            losses.end_epoch()
        losses.curve()
        best = min(best, time.perf_counter() - start)
    return best

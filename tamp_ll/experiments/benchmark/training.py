"""`training`: steps per second of one model through `fit_module` at the training batch
size, split into Lightning's overhead and a plain loop's forward, backward and optimizer
step."""

from __future__ import annotations

import time
from typing import Any

import numpy as np
import torch
from omegaconf import DictConfig

from tamp_ll.experiments.benchmark.base import (
    NAVIGATE_SHAPE,
    benchmark_models,
    best_time,
    settings,
)
from tamp_ll.experiments.common import build_trainer_settings

TRAIN_BATCHES_PER_EPOCH = 8


def training_speed(cfg: DictConfig) -> dict[str, Any]:
    """Steps per second of one model through `fit_module` under each `trainer.loop`, and
    where a step's time goes."""
    from dataclasses import replace

    from tamp_ll.learning.datamodules import RetrainDataModule

    bench = settings(cfg)
    batch = int(bench["train_batch_size"])
    trainer = build_trainer_settings(cfg)
    rng = np.random.default_rng(0)
    num_rows = batch * TRAIN_BATCHES_PER_EPOCH
    x = rng.uniform(0, 1, (num_rows, NAVIGATE_SHAPE["x_dim"]))
    phi = rng.uniform(-1, 1, (num_rows, NAVIGATE_SHAPE["phi_dim"]))
    z = rng.uniform(0, 1, (num_rows, NAVIGATE_SHAPE["z_dim"]))
    model = benchmark_models(cfg)[0]
    model.fit_ranges(x, z)
    tensors = model.training_tensors(x, phi, z)
    epochs = max(2, -(-int(bench["train_steps"]) // TRAIN_BATCHES_PER_EPOCH))

    def fit(num_epochs: int, loop: str, precision: str) -> tuple[float, int]:
        t0 = time.perf_counter()
        data = RetrainDataModule(tensors, None, batch, 0)
        steps = model.fit(data, num_epochs, 0, replace(trainer, loop=loop, precision=precision))
        return time.perf_counter() - t0, steps

    # (label, loop, precision): the loops at the run's precision, and the plain loop at
    # bf16-mixed beside them (trainer.precision).
    loops = [("lightning", "lightning", trainer.precision)]
    if trainer.accelerator == "cpu":
        loops += [
            ("plain", "plain", trainer.precision),
            ("plain, bf16-mixed", "plain", "bf16-mixed"),
        ]
    timed: dict[str, dict[str, float]] = {}
    for name, loop, precision in loops:
        fit(1, loop, precision)  # warm-up (imports, first-call allocations)
        short_s, short_steps = fit(1, loop, precision)
        long_s, long_steps = fit(epochs, loop, precision)
        per_step = (long_s - short_s) / max(long_steps - short_steps, 1)
        timed[name] = {
            "steps": long_steps,
            "fit_s": long_s,
            "steps_per_second": long_steps / long_s,
            "ms_per_step": 1e3 * per_step,
            "fit_fixed_overhead_s": max(short_s - short_steps * per_step, 0.0),
        }
    loop_ms = plain_loop_step(model, tensors, batch)
    lightning = timed["lightning"]
    from tamp_ll.experiments.logging_cost import fit_logging_cost

    # Recording each epoch's loss and writing it to a csv logger (issue 34's goal: <= 5%).
    logging_cost = fit_logging_cost(
        epochs=max(epochs, 2), batches_per_epoch=TRAIN_BATCHES_PER_EPOCH, repeats=3
    )
    return {
        "loss_logging": logging_cost,
        "batch_size": batch,
        **lightning,
        "steps_per_second_marginal": (
            1e3 / lightning["ms_per_step"] if lightning["ms_per_step"] > 0 else None
        ),
        "loops": timed,
        "plain_loop_ms": {name: 1e3 * s for name, s in loop_ms.items()},
        "lightning_overhead_ms_per_step": lightning["ms_per_step"] - 1e3 * loop_ms["total"],
        "forward_matmul_floor_ms": 1e3 * training_matmul_floor(model, batch),
    }


def plain_loop_step(model: Any, tensors: tuple, batch: int, steps: int = 40) -> dict[str, float]:
    """Median seconds of forward, backward and Adam step of a plain PyTorch loop."""
    optimizer = torch.optim.Adam(model.parameters(), lr=model.config.learning_rate)
    model.train()
    times: dict[str, list[float]] = {"forward": [], "backward": [], "optimizer": [], "total": []}
    num_rows = tensors[0].shape[0]
    for step in range(steps):
        start = (step * batch) % num_rows
        part = tuple(t[start : start + batch] for t in tensors)
        t0 = time.perf_counter()
        loss = model.part_loss(*part)
        t1 = time.perf_counter()
        optimizer.zero_grad(set_to_none=True)
        loss.backward()
        t2 = time.perf_counter()
        optimizer.step()
        t3 = time.perf_counter()
        for name, value in (
            ("forward", t1 - t0),
            ("backward", t2 - t1),
            ("optimizer", t3 - t2),
            ("total", t3 - t0),
        ):
            times[name].append(value)
    model.eval()
    return {name: float(np.median(values)) for name, values in times.items()}


def training_matmul_floor(model: Any, batch: int, repeats: int = 20) -> float:
    """Seconds of a training step's forward matrix products (noise and aux pass) alone.

    Backward costs about twice the forward products, so a step's floor is about 3x this.
    """
    widths = [model.x_dim + model.phi_dim + model.time_dim] + [model.config.hidden_dim] * (
        model.config.num_hidden_layers
    )
    inputs = [torch.rand(batch, w) for w in widths[:-1]]
    weights = [torch.rand(a, b) for a, b in zip(widths[:-1], widths[1:], strict=True)]
    heads = [torch.rand(widths[-1], model.phi_dim), torch.rand(widths[-1], model.z_dim)]
    last = torch.rand(batch, widths[-1])

    def products() -> None:
        for head in heads:  # the noise pass and the aux pass
            for a, w in zip(inputs, weights, strict=True):
                torch.mm(a, w)
            torch.mm(last, head)

    return best_time(products, repeats)

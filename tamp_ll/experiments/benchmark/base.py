"""What the benchmark sections share: the `benchmark` settings, the min-over-repeats timer
and the untrained models of the books NavigateTo shape that sampling and training time."""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Any

from omegaconf import DictConfig

from tamp_ll.experiments.common import container

# The books NavigateTo controller's model: 16 features, 2 params, 7 aux signals.
NAVIGATE_SHAPE = {"x_dim": 16, "phi_dim": 2, "z_dim": 7}


def settings(cfg: DictConfig) -> dict[str, Any]:
    """The `benchmark` section as a plain dict."""
    return container(cfg.benchmark)


def best_time(fn: Callable[[], Any], repeats: int) -> float:
    """The fastest of `repeats` calls, in seconds (after one warm-up call)."""
    fn()
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def benchmark_models(cfg: DictConfig) -> list[Any]:
    """Two untrained models of the books NavigateTo shape (timing needs no training)."""
    from tamp_ll.models.diffusion import DiffusionModel
    from tamp_ll.models.fitting import seeded_init

    config = container(cfg.model)
    low, high = [-1.0] * NAVIGATE_SHAPE["phi_dim"], [1.0] * NAVIGATE_SHAPE["phi_dim"]
    return [
        seeded_init(
            seed,
            DiffusionModel,
            NAVIGATE_SHAPE["x_dim"],
            NAVIGATE_SHAPE["phi_dim"],
            NAVIGATE_SHAPE["z_dim"],
            low,
            high,
            config,
        ).eval()
        for seed in (0, 1)
    ]

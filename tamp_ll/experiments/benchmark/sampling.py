"""`sampling`: learned us per candidate for each k (`benchmark.sampling_steps`) and batch
size (`benchmark.batch_sizes`): the NumPy pass of one model, of the specialized + generic
pair stacked, and the torch reference, against the matmul floor (the pass's matrix products
alone, one `torch.mm` each)."""

from __future__ import annotations

from collections.abc import Callable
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


def matmul_floor(model: Any, k: int, batch: int, repeats: int) -> float:
    """Seconds of the matrix products of one k-step draw of `batch` candidates, alone.

    The pass's products: k + 1 trunk evaluations (k reverse steps and the aux head), each
    phi by the first layer's phi columns, every hidden layer, and one head; one `torch.mm`
    each into preallocated outputs (no element-wise work, no noise).
    """
    hidden = model.config.hidden_dim
    phi = torch.rand(batch, model.phi_dim)
    w_phi = torch.rand(model.phi_dim, hidden)
    hidden_w = [torch.rand(hidden, hidden) for _ in range(model.config.num_hidden_layers - 1)]
    head = torch.rand(hidden, model.phi_dim)
    first, nxt = torch.empty(batch, hidden), torch.empty(batch, hidden)
    out = torch.empty(batch, model.phi_dim)

    def products() -> None:
        for _ in range(k + 1):
            torch.mm(phi, w_phi, out=first)
            a, b = first, nxt
            for weight in hidden_w:
                torch.mm(a, weight, out=b)
                a, b = b, a
            torch.mm(a, head, out=out)

    return best_time(products, repeats)


def sampling_speed(cfg: DictConfig) -> dict[str, Any]:
    """us per candidate per (k, batch size) for each sampling path, and the matmul floor."""
    from tamp_ll.models.sampling import draw_candidates_jointly

    bench = settings(cfg)
    models = benchmark_models(cfg)
    x = np.zeros(NAVIGATE_SHAPE["x_dim"])
    rows = []
    for k in bench["sampling_steps"]:
        for batch in bench["batch_sizes"]:
            # Fewer repeats where one pass is long: the minimum settles quickly there.
            repeats = max(3, min(bench["repeats"], 20_000 // (k * batch)))
            for model in models:
                model.set_sampling(sampling_steps=k, sampling_backend="numpy")

            def draw(backend: str, batch: int = batch) -> Callable[[], Any]:
                def call() -> Any:
                    models[0].set_sampling(sampling_backend=backend)
                    return models[0].draw_candidates(x, batch, torch.Generator().manual_seed(0))

                return call

            def pair(batch: int = batch) -> Any:
                generators = [torch.Generator().manual_seed(s) for s in (0, 1)]
                return draw_candidates_jointly(models, x, batch, generators)

            numpy_s = best_time(draw("numpy"), repeats)
            pair_s = best_time(pair, repeats)
            torch_s = best_time(draw("torch"), repeats)
            floor_s = matmul_floor(models[0], k, batch, repeats)
            rows.append(
                {
                    "k": k,
                    "batch": batch,
                    "numpy_us_per_candidate": 1e6 * numpy_s / batch,
                    "pair_us_per_candidate": 1e6 * pair_s / (2 * batch),
                    "torch_us_per_candidate": 1e6 * torch_s / batch,
                    "floor_us_per_candidate": 1e6 * floor_s / batch,
                    "numpy_over_floor": numpy_s / floor_s,
                }
            )
    for model in models:
        model.set_sampling(sampling_backend="numpy")
    return {"rows": rows}

"""Paper-ready matplotlib figures from run summaries."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from tamp_ll.analysis.methods import OTHER_COLOR, method_color


def plot_sampler_comparison(
    per_sampler: dict[str, dict[str, Any]], path: str | Path, title: str = ""
) -> None:
    """Two panels: mean samples per solved problem and solve rate, one bar per sampler."""
    names = list(per_sampler)
    colors = [method_color(n) or OTHER_COLOR for n in names]
    samples = [per_sampler[n]["mean_samples_per_solved"] or 0.0 for n in names]
    rates = [100.0 * per_sampler[n]["solve_rate"] for n in names]
    fig, axes = plt.subplots(1, 2, figsize=(7.5, 3.0), dpi=150)
    axes[0].bar(names, samples, color=colors)
    axes[0].set_ylabel("samples per solved problem")
    axes[1].bar(names, rates, color=colors)
    axes[1].set_ylabel("problems solved (%)")
    axes[1].set_ylim(0, 100)
    for ax in axes:
        ax.tick_params(axis="x", rotation=30)
        ax.spines[["top", "right"]].set_visible(False)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)


def plot_distributions(
    panels: dict[str, Any],
    controller: Any,
    path: str | Path,
    title: str = "",
    max_points: int = 1000,
    seed: int = 0,
    background: Any = None,
    example: Any = None,
) -> None:
    """Side-by-side scatter plots of 2D parameter samples (paper Figs. 2-3)."""
    import numpy as np

    rng = np.random.default_rng(seed)
    fig, axes = plt.subplots(1, len(panels), figsize=(3.0 * len(panels), 3.2), dpi=150)
    for ax, (name, points) in zip(np.atleast_1d(axes), panels.items(), strict=True):
        points = np.asarray(points)
        if len(points) > max_points:
            points = points[rng.choice(len(points), size=max_points, replace=False)]
        if background is not None and example is not None:
            background(ax, example)
        ax.scatter(points[:, 0], points[:, 1], s=3, alpha=0.5, color="tab:blue", linewidths=0)
        ax.set_xlim(controller.low[0], controller.high[0])
        ax.set_ylim(controller.low[1], controller.high[1])
        ax.set_aspect("equal")
        ax.set_title(f"{name} (n={len(points)})", fontsize=8)
        ax.set_xlabel(controller.param_names[0], fontsize=8)
        ax.set_ylabel(controller.param_names[1], fontsize=8)
        ax.tick_params(labelsize=7)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)

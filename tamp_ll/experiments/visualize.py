"""`experiment=visualize` (paper Figs. 2-3): observed vs learned valid / success distributions.

For the domain's visualized step (NavigateTo in push, the first placement in lshape), uniform
params are drawn on seeded problems and labelled by the domain as valid (the step passes)
and success (the problem can then be completed). One diffusion sampler is trained on the
valid set and one on the success set; both, and the uniform sampler, are then executed on
fresh problems.
"""

from __future__ import annotations

import logging
import time
from typing import Any

import numpy as np
import torch
from omegaconf import DictConfig, OmegaConf
from tqdm import tqdm

from tamp_ll.core.interfaces import Domain
from tamp_ll.core.io import outputs_line, write_json_atomic
from tamp_ll.core.seeding import problem_rngs, seed_everything
from tamp_ll.experiments.common import (
    ConfigError,
    RunContext,
    build_domain,
    build_trainer_settings,
    positive_float,
    positive_int,
)
from tamp_ll.learning.datamodules import RetrainDataModule
from tamp_ll.models.diffusion import DiffusionModel
from tamp_ll.models.fitting import seeded_init
from tamp_ll.models.scaling import box_to_unit

log = logging.getLogger(__name__)
COLLECT_STREAM, EVAL_STREAM = 1, 2
LABELS = ("valid", "success")


def labelled_samples(
    domain: Domain, seed: int, num_problems: int, per_problem: int, stream: int, progress: bool
) -> dict[str, np.ndarray]:
    """Uniform params of the visualized step on seeded problems, with features, aux and labels."""
    rows: dict[str, list] = {"x": [], "phi": [], "z": [], "valid": [], "success": [], "problem": []}
    rng = np.random.default_rng([seed, stream, 99])
    for index in tqdm(range(num_problems), desc=f"label {domain.name}", disable=not progress):
        task = domain.sample_task(problem_rngs(seed, index, stream)[0])
        op = domain.visualized_step(task)
        x = domain.features(task.init, op.objects)
        for _ in range(per_problem):
            params = rng.uniform(op.controller.low_array, op.controller.high_array)
            valid, success = domain.label(task, params)
            rows["x"].append(x)
            rows["phi"].append(params)
            rows["z"].append(domain.aux_signals(task.init, op, params))
            rows["valid"].append(valid)
            rows["success"].append(success)
            rows["problem"].append(index)
    return {k: np.asarray(v) for k, v in rows.items()}


def mmd_rbf(a: np.ndarray, b: np.ndarray, bandwidth: float) -> float:
    """sqrt of the (biased, hence non-negative) squared MMD with an RBF kernel."""

    def kernel_mean(p: np.ndarray, q: np.ndarray) -> float:
        d2 = np.sum((p[:, None, :] - q[None, :, :]) ** 2, axis=2)
        return float(np.mean(np.exp(-d2 / (2 * bandwidth**2))))

    value = kernel_mean(a, a) + kernel_mean(b, b) - 2 * kernel_mean(a, b)
    return float(np.sqrt(max(value, 0.0)))


def validate(cfg: DictConfig) -> None:
    """The domain must have a visualized step; sizes must be positive."""
    domain = build_domain(cfg)
    if not hasattr(domain, "label") or not hasattr(domain, "visualized_step"):
        raise ConfigError(
            f"domain {domain.name} has no visualized step (use domain=push or lshape)"
        )
    for key in (
        "num_collect_problems",
        "samples_per_collect_problem",
        "num_eval_problems",
        "samples_per_eval_problem",
        "mmd_max_points",
        "plot_max_points",
    ):
        positive_int(cfg, f"visualize.{key}")
    positive_float(cfg, "visualize.mmd_bandwidth")


def run(cfg: DictConfig, ctx: RunContext) -> dict[str, Any]:
    """Collect, train the two samplers, evaluate, plot; write summary.json and the figure."""
    vis = cfg.visualize
    seed = ctx.seed
    run_dir = ctx.run_dir
    seed_everything(seed, cfg.torch_threads)
    domain = build_domain(cfg)
    trainer = build_trainer_settings(cfg)
    num_collect = int(vis.num_collect_problems)
    per_problem = int(vis.samples_per_collect_problem)
    num_eval = int(vis.num_eval_problems)
    per_eval = int(vis.samples_per_eval_problem)
    start = time.perf_counter()
    data = labelled_samples(domain, seed, num_collect, per_problem, COLLECT_STREAM, cfg.progress)
    collect_s = time.perf_counter() - start

    example = domain.sample_task(problem_rngs(seed, 0, COLLECT_STREAM)[0])
    controller = domain.visualized_step(example).controller
    model_config = OmegaConf.to_container(cfg.model, resolve=True)
    models: dict[str, DiffusionModel] = {}
    for label in LABELS:
        mask = data[label]
        if mask.sum() < 2:
            raise ConfigError(
                f"only {int(mask.sum())} {label} samples: raise visualize.num_collect_problems"
            )
        model_seed = seed + LABELS.index(label)
        model = seeded_init(
            model_seed,
            DiffusionModel,
            data["x"].shape[1],
            controller.dim,
            data["z"].shape[1],
            list(controller.low),
            list(controller.high),
            model_config,
        )
        x, phi, z = data["x"][mask], data["phi"][mask], data["z"][mask]
        model.fit_ranges(x, z)
        tensors = model.training_tensors(x, phi, z)
        datamodule = RetrainDataModule(tensors, None, model.config.batch_size, model_seed)
        model.fit(datamodule, int(cfg.model.epochs), model_seed, trainer)
        models[label] = model
    fit_s = time.perf_counter() - start - collect_s

    # Learned distributions on the collection problems: one draw per observed sample's state.
    generator = torch.Generator().manual_seed(seed)
    learned = {label: models[label].sample(data["x"][data[label]], generator) for label in LABELS}
    low, high = controller.low_array, controller.high_array

    def unit(p: np.ndarray) -> np.ndarray:
        return (box_to_unit(p, low, high) + 1.0) / 2.0

    bandwidth = float(vis.mmd_bandwidth)
    limit = int(vis.mmd_max_points)
    rng = np.random.default_rng([seed, 5])

    def subsample(p: np.ndarray) -> np.ndarray:
        return p[rng.choice(len(p), size=min(limit, len(p)), replace=False)]

    uniform_draws = rng.uniform(low, high, size=(limit, len(low)))
    distance = {
        label: mmd_rbf(
            subsample(unit(data["phi"][data[label]])), subsample(unit(learned[label])), bandwidth
        )
        for label in LABELS
    }
    distance_uniform = {
        label: mmd_rbf(subsample(unit(data["phi"][data[label]])), unit(uniform_draws), bandwidth)
        for label in LABELS
    }

    rates = evaluate(domain, models, seed, num_eval, per_eval, cfg.progress)
    figure = run_dir / f"{domain.name}_distributions.png"
    from tamp_ll.analysis.plots import plot_distributions

    plot_distributions(
        {
            "Valid, observed": data["phi"][data["valid"]],
            "Success, observed": data["phi"][data["success"]],
            "Valid, learned": learned["valid"],
            "Success, learned": learned["success"],
        },
        controller,
        figure,
        title=f"{domain.name}: {controller.name} parameters",
        max_points=int(vis.plot_max_points),
        seed=seed,
        background=getattr(domain, "draw_param_space", None),
        example=example,
    )
    summary = {
        "experiment": "visualize",
        "domain": domain.name,
        "seed": seed,
        "visualized_step": domain.visualized_step(example).operator.name,
        "samplers": rates,
        "distance": distance,
        "distance_uniform_reference": distance_uniform,
        "distance_metric": f"MMD, RBF kernel, bandwidth {bandwidth} on params scaled to [0, 1]",
        "observed": {
            "num_samples": int(len(data["valid"])),
            "valid_fraction": float(data["valid"].mean()),
            "success_fraction": float(data["success"].mean()),
            "num_valid": int(data["valid"].sum()),
            "num_success": int(data["success"].sum()),
        },
        "figure": figure.name,
        "timings_s": {"collect": collect_s, "fit": fit_s, "total": time.perf_counter() - start},
        **ctx.identity,
    }
    write_json_atomic(run_dir / "summary.json", summary)
    log.info("%s: %s; distance %s", domain.name, rates, distance)
    log.info("%s", outputs_line(run_dir, (figure.name, "summary.json")))
    return summary


def evaluate(
    domain: Domain,
    models: dict[str, DiffusionModel],
    seed: int,
    num_problems: int,
    per_problem: int,
    progress: bool,
) -> dict[str, dict[str, float]]:
    """Valid and success rates of uniform and both learned samplers on fresh problems."""
    rng = np.random.default_rng([seed, EVAL_STREAM, 99])
    generator = torch.Generator().manual_seed(seed + 17)
    counts = {name: np.zeros(2) for name in ("uniform", "learned_valid", "learned_success")}
    for index in tqdm(range(num_problems), desc=f"evaluate {domain.name}", disable=not progress):
        task = domain.sample_task(problem_rngs(seed, index, EVAL_STREAM)[0])
        op = domain.visualized_step(task)
        x = np.repeat(domain.features(task.init, op.objects)[None, :], per_problem, axis=0)
        draws = {
            "uniform": rng.uniform(
                op.controller.low_array, op.controller.high_array, (per_problem, op.controller.dim)
            ),
            "learned_valid": models["valid"].sample(x, generator),
            "learned_success": models["success"].sample(x, generator),
        }
        for name, params in draws.items():
            counts[name] += np.sum([domain.label(task, p) for p in params], axis=0)
    total = num_problems * per_problem
    return {
        name: {"valid_rate": float(c[0] / total), "success_rate": float(c[1] / total)}
        for name, c in counts.items()
    }

"""`experiment=benchmark`: how fast sampling, training and planning are (docs/performance.md).

Four sections (`benchmark.sections`), each timed on this machine, min over repeats:

- `uniform`: the uniform sampler's samples per second on books;
- `sampling`: learned us per candidate for each k (`benchmark.sampling_steps`) and batch size
  (`benchmark.batch_sizes`): the NumPy pass of one model, of the specialized + generic pair
  stacked, and the torch reference, against the matmul floor (the pass's matrix products
  alone, one `torch.mm` each);
- `training`: steps per second of one model through `fit_module` at the training batch size,
  split into Lightning's overhead and a plain loop's forward, backward and optimizer step;
- `side_by_side`: a small books bank (K = `benchmark.side_by_side_train_problems`) trained
  here, then uniform and the mixture (the run's `model.sampling_*`; optionally also today's
  100-step torch sampler) plan the same evaluation problems.

Writes benchmark.json and benchmark.md, and logs the table.
"""

from __future__ import annotations

import logging
import math
import os
import time
from collections.abc import Callable
from typing import Any

import numpy as np
import torch
from omegaconf import DictConfig, OmegaConf

from tamp_ll.core.io import write_json_atomic
from tamp_ll.core.seeding import seed_everything
from tamp_ll.experiments.common import (
    ConfigError,
    RunContext,
    build_domain,
    build_model_config,
    build_planner_config,
    build_sampler,
    build_trainer_settings,
    check_task_generation,
    container,
    positive_int,
    summarize,
)

log = logging.getLogger(__name__)
SECTIONS = ("uniform", "sampling", "training", "side_by_side")
BENCHMARK_DOMAIN = "books"
# The books NavigateTo controller's model: 16 features, 2 params, 7 aux signals.
NAVIGATE_SHAPE = {"x_dim": 16, "phi_dim": 2, "z_dim": 7}
UNIFORM_STREAM = 3  # problems of the uniform section (the side-by-side uses offline's streams)
TRAIN_BATCHES_PER_EPOCH = 8


def settings(cfg: DictConfig) -> dict[str, Any]:
    """The `benchmark` section as a plain dict."""
    return container(cfg.benchmark)


def validate(cfg: DictConfig) -> None:
    """Sizes, sections and the books domain, before anything is timed."""
    if cfg.benchmark is None:
        raise ConfigError("experiment=benchmark needs the benchmark section")
    bench = settings(cfg)
    unknown = sorted(set(bench["sections"]) - set(SECTIONS))
    if unknown or not bench["sections"]:
        raise ConfigError(
            f"benchmark.sections must list some of {', '.join(SECTIONS)}, got {bench['sections']}"
        )
    for key in (
        "uniform_problems",
        "repeats",
        "train_steps",
        "train_batch_size",
        "side_by_side_train_problems",
        "side_by_side_eval_problems",
        "side_by_side_repeats",
    ):
        positive_int(cfg, f"benchmark.{key}")
    for key in ("batch_sizes", "sampling_steps"):
        values = bench[key]
        if not values or any(
            not isinstance(v, int) or isinstance(v, bool) or v < 1 for v in values
        ):
            raise ConfigError(f"benchmark.{key} must be a non-empty list of positive integers")
    model = build_model_config(cfg)
    too_many = [k for k in bench["sampling_steps"] if k > model.num_diffusion_steps]
    if too_many:
        raise ConfigError(
            f"benchmark.sampling_steps {too_many} exceed model.num_diffusion_steps = "
            f"{model.num_diffusion_steps}"
        )
    domain = build_domain(cfg)
    if domain.name != BENCHMARK_DOMAIN:
        raise ConfigError(f"experiment=benchmark runs on books, got domain={domain.name}")
    check_task_generation(domain)
    build_trainer_settings(cfg)


def run(cfg: DictConfig, ctx: RunContext) -> dict[str, Any]:
    """Time every section in `benchmark.sections`; write benchmark.json and benchmark.md."""
    seed_everything(ctx.seed, cfg.torch_threads)
    bench = settings(cfg)
    start = time.perf_counter()
    result: dict[str, Any] = {
        "experiment": "benchmark",
        "machine": machine_info(),
        "model": container(cfg.model),
        "benchmark": bench,
        **ctx.identity,
    }
    sections: dict[str, Callable[[], dict[str, Any]]] = {
        "uniform": lambda: uniform_speed(cfg, ctx),
        "sampling": lambda: sampling_speed(cfg),
        "training": lambda: training_speed(cfg),
        "side_by_side": lambda: side_by_side(cfg, ctx),
    }
    for name in bench["sections"]:
        t0 = time.perf_counter()
        result[name] = sections[name]()
        result[name]["section_s"] = time.perf_counter() - t0
        log.info("benchmark %s done in %.0f s", name, result[name]["section_s"])
        write_json_atomic(ctx.run_dir / "benchmark.json", result)
    result["wall_time_s"] = time.perf_counter() - start
    result["machine"]["load_average_end"] = list(os.getloadavg())
    table = benchmark_table(result)
    (ctx.run_dir / "benchmark.md").write_text(table + "\n")
    write_json_atomic(ctx.run_dir / "benchmark.json", result)
    log.info("benchmark (%.0f s):\n%s", result["wall_time_s"], table)
    return result


def machine_info() -> dict[str, Any]:
    """Cores, threads and the load at the start (timings on a busy machine are noisy)."""
    return {
        "cpu_count": os.cpu_count(),
        "torch_threads": torch.get_num_threads(),
        "torch": torch.__version__,
        "numpy": np.__version__,
        "load_average_start": list(os.getloadavg()),
    }


def best_time(fn: Callable[[], Any], repeats: int) -> float:
    """The fastest of `repeats` calls, in seconds (after one warm-up call)."""
    fn()
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


# ----- uniform -----------------------------------------------------------------------------
def uniform_speed(cfg: DictConfig, ctx: RunContext) -> dict[str, Any]:
    """The uniform sampler on `benchmark.uniform_problems` books problems."""
    from tamp_ll.experiments.offline import UNIFORM_SAMPLER
    from tamp_ll.experiments.parallel import PlanRecipe, plan_indices

    recipe = PlanRecipe(
        domain=container(cfg.domain),
        sampler=UNIFORM_SAMPLER,
        planner=container(cfg.planner),
        torch_threads=cfg.torch_threads,
    )
    outcomes = plan_indices(
        recipe, ctx.seed, UNIFORM_STREAM, range(int(cfg.benchmark.uniform_problems))
    )
    records = [o.record for o in outcomes]
    summary = summarize(records, sum(r["timings"]["total_s"] for r in records))
    calls = sum(r["num_sampler_calls"] for r in records)
    return {
        "num_problems": summary["num_problems"],
        "solve_rate": summary["solve_rate"],
        "samples_per_second": summary["samples_per_second"],
        "us_per_draw": 1e6 * summary["time_breakdown_s"]["sampling"] / max(calls, 1),
        "us_per_simulated_sample": summary["us_per_simulated_sample"],
        "mean_time_per_problem_s": summary["mean_time_per_problem_s"],
    }


# ----- sampling ----------------------------------------------------------------------------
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


# ----- training ----------------------------------------------------------------------------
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
    return {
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


# ----- side by side ------------------------------------------------------------------------
def side_by_side(cfg: DictConfig, ctx: RunContext) -> dict[str, Any]:
    """A small books bank, then uniform and the mixture on the same evaluation problems.

    The bank is collected and fitted as `experiment=offline` does (its `train_banks`); the
    samplers then plan offline's evaluation stream, so the problems are those of an offline
    run with the same seed.
    """
    from tamp_ll.experiments import offline
    from tamp_ll.models.sampling import apply_sampling_settings

    bench = settings(cfg)
    study = offline_view(cfg, bench)
    build_planner_config(study)
    domain = build_domain(study)
    members = offline.members_of(study, domain)
    nodes = {name: container(offline.sampler_node(name)) for name in ("uniform", "mixture")}
    samplers = {name: build_sampler(node, domain) for name, node in nodes.items()}
    # The outcome-aware weighting beside the paper's, on the same bank and problems.
    nodes["mixture_competence"] = container(offline.sampler_node("mixture@competence"))
    summary: dict[str, Any] = {}
    t0 = time.perf_counter()
    banks = offline.train_banks(study, members, samplers, ctx.seed, ctx.run_dir, summary)
    train_s = time.perf_counter() - t0
    bank = banks[members[0][0]]
    # (name, sampler config, sampling overrides, sampler overrides); timed `repeats` times,
    # interleaved, so a slow minute of a shared machine hits every sampler alike.
    runs: list[tuple[str, str, dict[str, Any], dict[str, Any]]] = [
        ("uniform", "uniform", {}, {}),
        ("mixture", "mixture", {}, {}),
        ("mixture_reuse", "mixture", {}, {"reuse_unchosen": True}),
        ("mixture_competence", "mixture_competence", {}, {}),
    ]
    results: dict[str, dict[str, Any]] = {}
    times: dict[str, list[float]] = {name: [] for name, *_ in runs}
    for repeat in range(int(bench["side_by_side_repeats"])):
        for name, entry, _, node_overrides in runs:
            stats = plan_side(
                study, ctx, name, {**nodes[entry], **node_overrides},
                bank if entry != "uniform" else None, write=repeat == 0,
            )  # fmt: skip
            times[name].append(stats["mean_time_per_problem_s"])
            results.setdefault(name, stats)
    if bench["side_by_side_baseline"]:
        # The sampler before few-step sampling: k = T ancestral steps through torch (once).
        reference = {
            "sampling_steps": int(cfg.model.num_diffusion_steps),
            "sampling_eta": 1.0,
            "sampling_backend": "torch",
        }
        sampling = apply_sampling_settings(bank, {**container(cfg.model), **reference})
        results["mixture_reference"] = plan_side(
            study, ctx, "mixture_reference", nodes["mixture"], bank
        )
        results["mixture_reference"]["sampling_settings"] = sampling
        results["mixture_reference"]["reverse_steps"] = bank.config.reverse_steps
        times["mixture_reference"] = [results["mixture_reference"]["mean_time_per_problem_s"]]
        apply_sampling_settings(bank, container(cfg.model))
    for name, stats in results.items():
        stats["time_per_problem_s_repeats"] = times[name]
        stats["median_time_per_problem_s"] = float(np.median(times[name]))
        if name != "uniform":
            stats.setdefault("reverse_steps", bank.config.reverse_steps)
    uniform = results["uniform"]["median_time_per_problem_s"]
    return {
        "train_problems": int(bench["side_by_side_train_problems"]),
        "eval_problems": int(bench["side_by_side_eval_problems"]),
        "repeats": int(bench["side_by_side_repeats"]),
        "train": summary.get("train", {}),
        "train_s": train_s,
        "samplers": results,
        "time_ratio_mixture_over_uniform": results["mixture"]["median_time_per_problem_s"]
        / uniform,
        "time_ratio_mixture_reuse_over_uniform": results["mixture_reuse"][
            "median_time_per_problem_s"
        ]
        / uniform,
        "time_ratio_competence_over_geometric": results["mixture_competence"][
            "median_time_per_problem_s"
        ]
        / results["mixture"]["median_time_per_problem_s"],
    }


def plan_side(
    study: DictConfig,
    ctx: RunContext,
    name: str,
    node: dict[str, Any],
    bank: Any,
    write: bool = True,
) -> dict[str, Any]:
    """One sampler on the evaluation problems: summary, draw costs, candidate-cache counts."""
    from tamp_ll.experiments.common import MetricsWriter
    from tamp_ll.experiments.offline import EVAL_STREAM
    from tamp_ll.experiments.parallel import PlanRecipe, build, plan_indices
    from tamp_ll.samplers.competence import outcome_weighting

    recipe = PlanRecipe(
        domain=container(study.domain),
        sampler=node,
        planner=container(study.planner),
        bank_state=bank.state() if bank is not None else None,
        torch_threads=study.torch_threads,
    )
    path = ctx.run_dir / f"metrics_{name}.jsonl"
    # An outcome-aware weighting merges its evidence as `experiment=offline` does.
    competence = outcome_weighting(build(recipe.with_token()).sampler)
    ledger = competence.new_ledger() if competence is not None else None
    with MetricsWriter(path, {**ctx.identity, "sampler": name}) as out:
        outcomes = plan_indices(
            recipe,
            ctx.seed,
            EVAL_STREAM,
            range(int(study.offline.num_eval_problems)),
            on_outcome=(lambda outcome: out.write(outcome.record)) if write else None,
            ledger=ledger,
        )
    records = [o.record for o in outcomes]
    stats = summarize(records, sum(r["timings"]["total_s"] for r in records))
    calls = sum(r["num_sampler_calls"] for r in records)
    stats["us_per_draw"] = 1e6 * stats["time_breakdown_s"]["sampling"] / max(calls, 1)
    # The sampler that just planned (in this process; plan_indices tokens the recipe alike).
    cache = getattr(build(recipe.with_token()).sampler, "cache", None)
    if cache is not None:
        stats["candidate_cache"] = {
            "reverse_passes": cache.reverse_passes,
            "joint_passes": cache.joint_passes,
            "candidates_drawn": cache.candidates_drawn,
            "candidates_used": cache.candidates_used,
            "us_per_draw_in_reverse_passes": 1e6 * cache.refill_s / max(calls, 1),
        }
    return stats


def offline_view(cfg: DictConfig, bench: dict[str, Any]) -> DictConfig:
    """The run's config with an `offline` section sized for the side-by-side run."""
    section = {
        "num_train_problems": int(bench["side_by_side_train_problems"]),
        "max_train_attempts": 10 * int(bench["side_by_side_train_problems"]),
        "num_eval_problems": int(bench["side_by_side_eval_problems"]),
        "eval_samplers": ["uniform", "mixture"],
    }
    return OmegaConf.merge(cfg, {"offline": section})


# ----- table -------------------------------------------------------------------------------
def benchmark_table(result: dict[str, Any]) -> str:
    """Markdown tables of every section that ran."""
    lines: list[str] = []

    def fmt(value: float | None, digits: int = 1) -> str:
        return "-" if value is None else f"{value:,.{digits}f}"

    if "uniform" in result:
        u = result["uniform"]
        lines += [
            "| uniform on books | value |",
            "|---|---:|",
            f"| samples per second | {fmt(u['samples_per_second'], 0)} |",
            f"| us per draw | {fmt(u['us_per_draw'])} |",
            f"| us per simulated sample | {fmt(u['us_per_simulated_sample'])} |",
            "",
        ]
    if "sampling" in result:
        lines += [
            "| k | batch | NumPy us/cand | pair (spec+gen) us/cand/model | torch reference "
            "us/cand | matmul floor us/cand | NumPy / floor |",
            "|---:|---:|---:|---:|---:|---:|---:|",
        ]
        for r in result["sampling"]["rows"]:
            lines.append(
                f"| {r['k']} | {r['batch']} | {fmt(r['numpy_us_per_candidate'])} | "
                f"{fmt(r['pair_us_per_candidate'])} | {fmt(r['torch_us_per_candidate'])} | "
                f"{fmt(r['floor_us_per_candidate'])} | {fmt(r['numpy_over_floor'], 2)} |"
            )
        lines.append("")
    if "training" in result:
        t = result["training"]
        loop = t["plain_loop_ms"]
        lines += [
            f"| training, batch {t['batch_size']} | value |",
            "|---|---:|",
            f"| steps per second (fit_module, {t['steps']} steps) | "
            f"{fmt(t['steps_per_second'], 0)} |",
            f"| ms per step (marginal) | {fmt(t['ms_per_step'], 2)} |",
            f"| fixed cost per fit (s) | {fmt(t['fit_fixed_overhead_s'], 2)} |",
            *(
                f"| `trainer.loop={name}`: steps per second / ms per step (marginal) | "
                f"{fmt(v['steps_per_second'], 0)} / {fmt(v['ms_per_step'], 2)} |"
                for name, v in t.get("loops", {}).items()
            ),
            f"| plain loop: forward / backward / Adam (ms) | {fmt(loop['forward'], 2)} / "
            f"{fmt(loop['backward'], 2)} / {fmt(loop['optimizer'], 2)} |",
            f"| Lightning overhead per step (ms) | {fmt(t['lightning_overhead_ms_per_step'], 2)} |",
            f"| forward matmul floor (ms; a step ~3x) | {fmt(t['forward_matmul_floor_ms'], 2)} |",
            "",
        ]
    if "side_by_side" in result:
        s = result["side_by_side"]
        lines += [
            f"| books, K={s['train_problems']}, {s['eval_problems']} problems | solved | "
            f"samples / attempted | time / problem (s), median of {s['repeats']} | us per "
            "draw | of which reverse passes | candidates used / drawn |",
            "|---|---:|---:|---:|---:|---:|---:|",
        ]
        for name, r in s["samplers"].items():
            cache = r.get("candidate_cache")
            passes = fmt(cache["us_per_draw_in_reverse_passes"]) if cache else "-"
            used = (
                f"{cache['candidates_used'] / max(cache['candidates_drawn'], 1):.0%}"
                if cache
                else "-"
            )
            label = f"{name} (k={r['reverse_steps']})" if "reverse_steps" in r else name
            lines.append(
                f"| {label} | {r['num_solved']}/{r['num_problems']} | "
                f"{fmt(r['mean_samples_per_attempted'], 0)} | "
                f"{fmt(r['median_time_per_problem_s'], 3)} | {fmt(r['us_per_draw'])} | "
                f"{passes} | {used} |"
            )
        lines.append(
            f"\nmixture / uniform time per problem: {s['time_ratio_mixture_over_uniform']:.2f}; "
            f"mixture_reuse / uniform: {s['time_ratio_mixture_reuse_over_uniform']:.2f}; "
            "competence / geometric mixture: "
            f"{s['time_ratio_competence_over_geometric']:.2f}"
        )
    return "\n".join(lines).rstrip()

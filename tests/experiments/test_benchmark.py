"""experiment=benchmark end to end at tiny sizes (what it writes, not how fast anything is)."""

import json
from pathlib import Path

import pytest

from tests.experiments.test_run_cli import run_cli

TINY = [
    "benchmark.uniform_problems=1",
    "benchmark.batch_sizes=[1,4]",
    "benchmark.sampling_steps=[4,1]",
    "benchmark.repeats=1",
    "benchmark.train_steps=2",
    "benchmark.train_batch_size=8",
    "benchmark.side_by_side_train_problems=2",
    "benchmark.side_by_side_eval_problems=1",
    "model.epochs=2",
    "model.hidden_dim=16",
    "model.num_diffusion_steps=4",
    "model.sampling_steps=2",
    "aux_norm.num_problems=2",
    "aux_norm.states_per_problem=10",
    "planner.max_samples_total=600",
    "benchmark.side_by_side_repeats=2",
    "benchmark.household_train_problems=2",
    "benchmark.household_eval_problems=2",
    "benchmark.household_repeats=2",
]
HOUSEHOLD_FAMILY = "boxing_books_up_for_storage"  # BenchmarkConfig's default


@pytest.fixture(scope="module")
def benchmark_run(tmp_path_factory) -> tuple[Path, str]:
    run_dir = tmp_path_factory.mktemp("benchmark")
    cache = tmp_path_factory.mktemp("cache")
    proc = run_cli(
        "experiment=benchmark",
        *TINY,
        f"aux_norm.cache_dir={cache}",
        f"hydra.run.dir={run_dir}",
    )
    return run_dir, proc.stdout + proc.stderr


def test_benchmark_writes_every_section(benchmark_run):
    run_dir, output = benchmark_run
    result = json.loads((run_dir / "benchmark.json").read_text())
    assert result["uniform"]["num_problems"] == 1 and result["uniform"]["samples_per_second"] > 0
    rows = result["sampling"]["rows"]
    assert [(r["k"], r["batch"]) for r in rows] == [(4, 1), (4, 4), (1, 1), (1, 4)]
    for row in rows:
        for key in ("numpy", "pair", "torch", "floor"):
            assert row[f"{key}_us_per_candidate"] > 0
    training = result["training"]
    assert training["batch_size"] == 8 and training["steps"] >= 2
    assert set(training["plain_loop_ms"]) == {"forward", "backward", "optimizer", "total"}
    loops = training["loops"]
    assert set(loops) == {"lightning", "plain", "plain, bf16-mixed"}
    assert loops["plain"]["steps"] == loops["plain, bf16-mixed"]["steps"] == training["steps"]
    logging_cost = training["loss_logging"]  # 8 batches per epoch of the timed fit
    assert logging_cost["steps"] == 8 * logging_cost["epochs"] and logging_cost["fit_s"] > 0
    assert logging_cost["isolated_ratio"] >= 1.0
    side = result["side_by_side"]
    assert set(side["samplers"]) == {
        "uniform",
        "mixture",
        "mixture_reuse",
        "mixture_competence",
        "mixture_reference",
    }
    assert len(side["samplers"]["mixture"]["time_per_problem_s_repeats"]) == 2
    assert side["time_ratio_competence_over_geometric"] > 0
    assert (run_dir / "metrics_mixture_competence.jsonl").exists()
    assert side["samplers"]["mixture_reference"]["sampling_settings"]["sampling_steps"] == 4
    # each row reports the k it ran with: the run's 2, the reference's T = 4
    assert side["samplers"]["mixture"]["reverse_steps"] == 2
    assert side["samplers"]["mixture_reference"]["reverse_steps"] == 4
    assert side["train"]["books"]["num_solved"] == 2
    for name in side["samplers"]:  # written once, whatever the repeats
        records = (run_dir / f"metrics_{name}.jsonl").read_text().splitlines()
        assert len(records) == 1
    assert (run_dir / "bank.pt").exists()
    table = (run_dir / "benchmark.md").read_text()
    assert "matmul floor" in table and "mixture / uniform time per problem" in table
    assert "| uniform on books |" in output  # the table is printed too


def test_benchmark_household_section(benchmark_run):
    """The household section (a default section): its own household domain and budgets, the
    hand-crafted sampler and the mixture at the bank's batch and at auto on the same
    problems, and each cache's drawn / used counts."""
    run_dir, _ = benchmark_run
    result = json.loads((run_dir / "benchmark.json").read_text())
    assert result["benchmark"]["sections"][-1] == "household"
    h = result["household"]
    assert h["family"] == HOUSEHOLD_FAMILY
    # The household budgets, not the run's planner.max_samples_total=600 (books).
    assert (h["planner"]["max_samples_total"], h["planner"]["max_samples_per_step"]) == (1000, 10)
    assert h["train"][HOUSEHOLD_FAMILY]["num_solved"] == 2
    samplers = h["samplers"]
    assert list(samplers) == ["handcrafted", "mixture", "mixture_auto"]
    assert {r["num_problems"] for r in samplers.values()} == {2}  # the same problems
    assert "candidate_cache" not in samplers["handcrafted"]
    for name, batch in (("mixture", 25), ("mixture_auto", 10)):  # the bank's 25; M x 1
        cache = samplers[name]["candidate_cache"]
        assert cache["candidate_batch_size"] == batch
        assert cache["reverse_passes"] > 0
        assert cache["candidates_drawn"] == batch * cache["reverse_passes"]
        assert 0 < cache["candidates_used"] <= cache["candidates_drawn"]
        assert cache["used_share"] == cache["candidates_used"] / cache["candidates_drawn"]
        assert len(samplers[name]["time_per_problem_s_repeats"]) == 2
    assert h["bank_candidate_batch_size"] == 25
    assert h["used_share_default"] == samplers["mixture"]["candidate_cache"]["used_share"]
    assert h["used_share_auto"] == samplers["mixture_auto"]["candidate_cache"]["used_share"]
    assert h["time_ratio_auto_over_default"] == pytest.approx(
        samplers["mixture_auto"]["median_time_per_problem_s"]
        / samplers["mixture"]["median_time_per_problem_s"]
    )
    # Its bank and metrics beside the side-by-side's, none overwritten.
    assert (run_dir / "household" / "bank.pt").exists() and (run_dir / "bank.pt").exists()
    for name in samplers:  # written once, whatever the repeats
        records = (run_dir / f"metrics_household_{name}.jsonl").read_text().splitlines()
        assert len(records) == 2
    assert len((run_dir / "metrics_mixture.jsonl").read_text().splitlines()) == 1
    table = (run_dir / "benchmark.md").read_text()
    assert f"| {HOUSEHOLD_FAMILY}, K=2, 2 problems, B=1000, M=10 |" in table
    for row in ("| handcrafted | ", "| mixture | ", "| mixture_auto | "):
        assert row in table
    assert "| time / problem, mixture_auto / mixture | " in table
    assert "| used / drawn, mixture (batch 25) | " in table
    assert "| used / drawn, mixture_auto | " in table


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        (["benchmark.household_train_problems=0"], "benchmark.household_train_problems must be"),
        (["benchmark.household_eval_problems=-2"], "benchmark.household_eval_problems must be"),
        (["benchmark.household_repeats=0"], "benchmark.household_repeats must be"),
        (["benchmark.household_family=attic"], "benchmark.household_family must be one of"),
    ],
)
def test_benchmark_refuses_bad_household_settings(overrides, message):
    from tamp_ll.experiments.common import ConfigError

    with pytest.raises(ConfigError, match=message) as info:
        validate_with(overrides)
    assert "\n" not in str(info.value)


def validate_with(overrides):
    from hydra import compose, initialize_config_module

    from tamp_ll.config.schema import register_schemas
    from tamp_ll.experiments import benchmark

    register_schemas()
    with initialize_config_module("tamp_ll.conf", version_base="1.3"):
        cfg = compose("config", overrides=["experiment=benchmark", *overrides])
    benchmark.validate(cfg)


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        (["benchmark.sections=[warp]"], "benchmark.sections"),
        (["benchmark.sampling_steps=[200]"], "exceed model.num_diffusion_steps"),
        (["benchmark.batch_sizes=[]"], "benchmark.batch_sizes"),
        (["domain=cups"], "runs on books"),
    ],
)
def test_benchmark_refuses_bad_settings(overrides, message):
    from tamp_ll.experiments.common import ConfigError

    with pytest.raises(ConfigError, match=message):
        validate_with(overrides)

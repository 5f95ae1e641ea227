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
]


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
    from hydra import compose, initialize_config_module

    from tamp_ll.config.schema import register_schemas
    from tamp_ll.experiments import benchmark
    from tamp_ll.experiments.common import ConfigError

    register_schemas()
    with initialize_config_module("tamp_ll.conf", version_base="1.3"):
        cfg = compose("config", overrides=["experiment=benchmark", *overrides])
    with pytest.raises(ConfigError, match=message):
        benchmark.validate(cfg)

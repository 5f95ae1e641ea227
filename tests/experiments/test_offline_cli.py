"""experiment=offline end to end (tiny budgets), then solve with the trained bank."""

import json
from pathlib import Path

import pytest

from tests.experiments.test_run_cli import read_metrics, run_cli

TINY = [
    "offline.num_train_problems=3",
    "offline.num_eval_problems=2",
    "offline.eval_samplers=[uniform,nsrt,specialized,generic,mixture]",
    "model.epochs=3",
    "model.num_diffusion_steps=10",
    "nsrt.regressor_epochs=3",
    "nsrt.classifier_epochs=3",
    "aux_norm.num_problems=2",
    "aux_norm.states_per_problem=10",
    "planner.max_samples_total=1500",
]


@pytest.fixture(scope="module")
def offline_run(tmp_path_factory) -> Path:
    run_dir = tmp_path_factory.mktemp("offline")
    cache = tmp_path_factory.mktemp("cache")
    run_cli(
        "experiment=offline",
        "domain=books",
        "seed=0",
        *TINY,
        f"aux_norm.cache_dir={cache}",
        f"hydra.run.dir={run_dir}",
    )
    return run_dir


def test_offline_writes_bank_dataset_metrics_and_table(offline_run):
    summary = json.loads((offline_run / "summary.json").read_text())
    assert summary["train"]["books"]["num_solved"] == 3
    assert set(summary["samplers"]) == {"uniform", "nsrt", "specialized", "generic", "mixture"}
    for mode, stats in summary["samplers"].items():
        assert stats["num_problems"] == 2
        records = read_metrics_file(offline_run / f"metrics_{mode}.jsonl")
        assert [r["index"] for r in records] == [0, 1]
        sources = set().union(*(r["source_counts"] for r in records))
        allowed = {"uniform"} | ({mode} if mode != "mixture" else {"specialized", "generic"})
        assert sources <= allowed
        assert {r["sampler"] for r in records} == {mode}
    assert summary["train"]["books"]["models"]["specialized:Pick[book]"] > 0
    assert (offline_run / "bank.pt").exists()
    assert (offline_run / "results.md").read_text().startswith("| sampler |")
    assert (offline_run / "samplers.png").read_bytes()[:4] == b"\x89PNG"


def read_metrics_file(path: Path) -> list[dict]:
    return (
        read_metrics(path.parent)
        if path.name == "metrics.jsonl"
        else [json.loads(line) for line in path.read_text().splitlines()]
    )


def test_solve_with_trained_bank_records_mixture_sources(offline_run, tmp_path):
    run_cli(
        "experiment=solve",
        "sampler=mixture",
        f"sampler.checkpoint={offline_run / 'bank.pt'}",
        "num_problems=2",
        "planner.max_samples_total=1500",
        f"hydra.run.dir={tmp_path}",
    )
    records = read_metrics(tmp_path)
    again = tmp_path / "again"
    run_cli(
        "experiment=solve",
        "sampler=mixture",
        f"sampler.checkpoint={offline_run / 'bank.pt'}",
        "num_problems=2",
        "planner.max_samples_total=1500",
        f"hydra.run.dir={again}",
    )
    strip = [{k: v for k, v in r.items() if k not in ("timings", "run_id")} for r in records]
    assert strip == [
        {k: v for k, v in r.items() if k not in ("timings", "run_id")} for r in read_metrics(again)
    ]
    sources = set().union(*(r["source_counts"] for r in records))
    assert sources & {"specialized", "generic"}

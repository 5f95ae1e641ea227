"""The Hydra entry point end to end: outputs, determinism, loggers and bad overrides."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


def run_cli(*overrides: str, check: bool = True) -> subprocess.CompletedProcess:
    cmd = [sys.executable, "-m", "tamp_ll.run", "progress=false", *overrides]
    proc = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, timeout=300)
    if check and proc.returncode != 0:
        raise AssertionError(f"exit {proc.returncode}:\n{proc.stderr[-3000:]}")
    return proc


def read_metrics(run_dir: Path) -> list[dict]:
    return [json.loads(line) for line in (run_dir / "metrics.jsonl").read_text().splitlines()]


def without_timings(records: list[dict]) -> list[dict]:
    """Records without what legitimately differs between two runs: timings and the run id."""
    return [{k: v for k, v in r.items() if k not in ("timings", "run_id")} for r in records]


@pytest.fixture(scope="module")
def solve_run(tmp_path_factory) -> Path:
    run_dir = tmp_path_factory.mktemp("solve")
    run_cli(
        "experiment=solve",
        "domain=books",
        "sampler=uniform",
        "num_problems=4",
        "seed=1",
        "planner.max_samples_total=3000",
        f"hydra.run.dir={run_dir}",
    )
    return run_dir


def test_solve_writes_metrics_summary_and_plan_image(solve_run):
    records = read_metrics(solve_run)
    assert [r["index"] for r in records] == [0, 1, 2, 3]
    for r in records:
        assert r["domain"] == "books"
        assert set(r["timings"]) >= {"task_planning_s", "sampling_s", "simulation_s", "total_s"}
        assert r["num_samples"] == (r["num_samples_drawn"] if r["solved"] else 3000)
        assert r["plan_length"] in ((16, 20) if r["solved"] else (0,))  # 4 or 5 books
        assert r["seed"] == 1 and r["run_id"] == records[0]["run_id"]
    summary = json.loads((solve_run / "summary.json").read_text())
    solved = [r for r in records if r["solved"]]
    assert summary["num_problems"] == 4 and summary["num_solved"] == len(solved)
    assert summary["solve_rate"] == pytest.approx(len(solved) / 4)
    assert summary["total_samples"] == sum(r["num_samples"] for r in records)
    assert summary["wall_time_s"] > 0
    if solved:
        assert summary["mean_samples_per_solved"] == pytest.approx(
            sum(r["num_samples"] for r in solved) / len(solved)
        )
        image = solve_run / summary["plan_images"][0]
        assert image.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_same_seed_same_metrics_apart_from_timings(solve_run, tmp_path):
    again = tmp_path / "again"
    run_cli(
        "experiment=solve",
        "domain=books",
        "sampler=uniform",
        "num_problems=4",
        "seed=1",
        "planner.max_samples_total=3000",
        f"hydra.run.dir={again}",
    )
    assert without_timings(read_metrics(again)) == without_timings(read_metrics(solve_run))
    other = tmp_path / "other"
    run_cli(
        "experiment=solve",
        "num_problems=4",
        "seed=2",
        "planner.max_samples_total=3000",
        f"hydra.run.dir={other}",
    )
    assert without_timings(read_metrics(other)) != without_timings(read_metrics(solve_run))


def test_csv_logger_and_fast_downward_backend(tmp_path):
    run_cli(
        "experiment=solve",
        "num_problems=2",
        "logger=csv",
        "planner.task_planner=fast_downward",
        "planner.max_samples_total=2000",
        f"hydra.run.dir={tmp_path}",
    )
    rows = (tmp_path / "metrics.csv").read_text().splitlines()
    header = rows[0].split(",")
    assert {"step", "index", "domain", "num_samples", "solved"} <= set(header) and len(rows) == 3
    first = dict(zip(header, rows[1].split(","), strict=True))
    assert first["domain"] == "books" and first["index"] == "0" and first["num_samples"].isdigit()
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["planner"]["task_planner"] == "fast_downward"


def test_wandb_logger_writes_an_offline_run_into_the_run_dir(tmp_path):
    run_cli(
        "experiment=solve",
        "num_problems=1",
        "logger=wandb",
        "planner.max_samples_total=1000",
        f"hydra.run.dir={tmp_path}",
    )
    runs = list((tmp_path / "wandb").glob("offline-run-*"))
    assert len(runs) == 1 and any(runs[0].rglob("*.wandb"))


@pytest.mark.parametrize("user_seed, recorded", [(None, "0"), ("random", "0"), ("7", "7")])
def test_a_run_pins_the_hash_seed_its_skeletons_depend_on(tmp_path, user_seed, recorded):
    # pyperplan's hFF iterates sets of strings: without a fixed hash seed, the same seed could
    # give other skeletons in another process. The run re-executes itself once, same pid.
    env = {k: v for k, v in os.environ.items() if k != "PYTHONHASHSEED"}
    if user_seed is not None:
        env["PYTHONHASHSEED"] = user_seed
    cmd = [sys.executable, "-m", "tamp_ll.run", "progress=false", "experiment=solve",
           "domain=books", "num_problems=1", "planner.max_samples_total=200",
           f"hydra.run.dir={tmp_path}"]  # fmt: skip
    proc = subprocess.Popen(cmd, cwd=REPO, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err.decode()[-2000:]
    run = json.loads((tmp_path / "run.json").read_text())
    assert run["python_hash_seed"] == recorded
    assert run["pid"] == proc.pid
    head = subprocess.run(["git", "-C", str(REPO), "rev-parse", "HEAD"], capture_output=True)
    if head.returncode == 0:  # run.json names the commit the run ran (and if it was dirty)
        assert run["code"]["commit"] == head.stdout.decode().strip()
        assert isinstance(run["code"]["dirty"], bool)

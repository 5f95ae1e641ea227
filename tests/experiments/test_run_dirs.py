"""One run per directory: concurrent runs, same-second runs, Ctrl-C and SIGTERM."""

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


_CHILDREN: list[subprocess.Popen] = []


@pytest.fixture(autouse=True)
def kill_children():
    """No test leaves a run behind, whether it passes, fails or times out."""
    yield
    while _CHILDREN:
        proc = _CHILDREN.pop()
        if proc.poll() is None:
            proc.kill()
        proc.communicate()


def start(*overrides: str, cwd: Path = REPO) -> subprocess.Popen:
    cmd = [sys.executable, "-m", "tamp_ll.run", "experiment=solve", "progress=false", *overrides]
    proc = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    _CHILDREN.append(proc)
    return proc


def wait_for(predicate, timeout: float = 120.0) -> None:
    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline:
            raise TimeoutError("condition not reached")
        time.sleep(0.05)


def lines(path: Path) -> list[dict]:
    if not path.exists():
        return []
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def test_a_second_run_into_a_busy_dir_is_refused_and_the_first_is_unharmed(tmp_path):
    first = start("num_problems=25", f"hydra.run.dir={tmp_path}")
    wait_for(lambda: len(lines(tmp_path / "metrics.jsonl")) >= 1)
    second = start("num_problems=25", f"hydra.run.dir={tmp_path}")
    _, err = second.communicate(timeout=120)
    assert second.returncode == 2 and "in use by another running process" in err
    assert len(err.strip().splitlines()) == 1
    first.communicate(timeout=300)
    assert first.returncode == 0
    assert [r["index"] for r in lines(tmp_path / "metrics.jsonl")] == list(range(25))
    assert json.loads((tmp_path / "run.json").read_text())["status"] == "finished"


def test_runs_started_together_get_their_own_default_dirs(tmp_path):
    procs = [start("num_problems=2", f"seed={seed}", cwd=tmp_path) for seed in (0, 1)]
    for proc in procs:
        proc.communicate(timeout=300)
        assert proc.returncode == 0
    runs = sorted((tmp_path / "outputs" / "solve" / "books").iterdir())
    assert len(runs) == 2 and runs[0].name != runs[1].name
    for run in runs:  # each dir is named for its own run's id
        assert run.name.endswith(f"_{lines(run / 'metrics.jsonl')[0]['run_id']}")
    seeds = {lines(run / "metrics.jsonl")[0]["seed"] for run in runs}
    ids = {lines(run / "metrics.jsonl")[0]["run_id"] for run in runs}
    assert seeds == {0, 1} and len(ids) == 2
    assert all(f"_seed{lines(run / 'metrics.jsonl')[0]['seed']}_" in run.name for run in runs)


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_interrupt_keeps_partial_results_and_says_so_in_one_line(sig, tmp_path):
    proc = start("num_problems=200", f"hydra.run.dir={tmp_path}")
    wait_for(lambda: len(lines(tmp_path / "metrics.jsonl")) >= 2)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err[-3000:]
    message = err.strip().splitlines()
    assert len(message) == 1 and message[0].startswith("interrupted after "), err
    done = lines(tmp_path / "metrics.jsonl")
    assert f"after {len(done)} of 200 problems" in message[0] and str(tmp_path) in message[0]
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["interrupted"] and summary["num_problems"] == len(done)
    assert json.loads((tmp_path / "run.json").read_text())["status"] == "interrupted"
    assert (tmp_path / "summary.json").stat().st_mode & 0o044 == 0o044  # group/other readable


def test_ctrl_c_while_offline_fits_models_is_one_line_and_keeps_the_summary(tmp_path):
    cmd = [
        sys.executable, "-m", "tamp_ll.run", "experiment=offline", "progress=false",
        "offline.num_train_problems=2", "offline.num_eval_problems=1", "model.epochs=500",
        "aux_norm.num_problems=1", f"aux_norm.cache_dir={tmp_path / 'cache'}",
        f"hydra.run.dir={tmp_path / 'run'}",
    ]  # fmt: skip
    env = {**__import__("os").environ, "TAMP_LL_INTERRUPT": "fit"}
    proc = subprocess.run(cmd, cwd=REPO, env=env, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 130, proc.stderr[-2000:]
    message = proc.stderr.strip().splitlines()
    assert len(message) == 1 and message[0].startswith("interrupted while collecting and fitting")
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["interrupted"] and summary["samplers"] == {}
    assert json.loads((tmp_path / "run" / "run.json").read_text())["status"] == "interrupted"


def test_a_run_dir_named_like_a_multirun_job_works(tmp_path):
    # multirun job dirs hold `=` and `,`; the preflight hands the dir back to Hydra quoted
    run_dir = tmp_path / "0_experiment=solve,seed=0"
    proc = start("num_problems=1", "planner.max_samples_total=300", f"hydra.run.dir='{run_dir}'")
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err[-2000:]
    assert json.loads((run_dir / "run.json").read_text())["status"] == "finished"
    assert len(lines(run_dir / "metrics.jsonl")) == 1


@pytest.mark.parametrize("delay_s", [0.3, 1.5, 4.0])
def test_a_signal_during_start_up_is_one_line_and_leaves_no_running_status(delay_s, tmp_path):
    # Start-up (imports, validation, claiming the dir, Hydra) takes seconds: a SIGTERM
    # anywhere in it ends with exit 130 and one line, never with a run stuck at `running`.
    run_dir = tmp_path / "run"
    proc = start("num_problems=200", f"hydra.run.dir={run_dir}")
    time.sleep(delay_s)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err[-3000:]
    message = err.strip().splitlines()
    assert len(message) == 1 and message[0].startswith("interrupted "), err
    status = (
        json.loads((run_dir / "run.json").read_text()) if (run_dir / "run.json").exists() else {}
    )
    assert status.get("status") in (None, "interrupted"), status


def test_a_non_ascii_run_dir_works(tmp_path):
    run_dir = tmp_path / "résumé_ünïcode"
    proc = start("num_problems=1", "planner.max_samples_total=300", f"hydra.run.dir='{run_dir}'")
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err[-2000:]
    assert json.loads((run_dir / "run.json").read_text())["status"] == "finished"

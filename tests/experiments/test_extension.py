"""A new sampler method costs one module and one config, and no change to the package."""

import json
import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
MODULE = '''
"""A sampler that draws uniformly from the middle half of each controller's box."""

import numpy as np

from tamp_ll.core.interfaces import Sampler


class CentreHalfSampler(Sampler):
    source = "centre_half"

    def __init__(self, shrink: float = 0.5) -> None:
        self.shrink = shrink

    def sample(self, state, ground_op, rng):
        low, high = ground_op.controller.low_array, ground_op.controller.high_array
        middle, half = (low + high) / 2, (high - low) * self.shrink / 2
        return rng.uniform(middle - half, middle + half), self.source
'''
CONFIG = "_target_: centre_half.CentreHalfSampler\nshrink: 0.5\n"


def test_a_sampler_added_outside_the_package_runs_in_solve_and_offline(tmp_path):
    (tmp_path / "code").mkdir()
    (tmp_path / "code" / "centre_half.py").write_text(MODULE)
    (tmp_path / "conf" / "sampler").mkdir(parents=True)
    (tmp_path / "conf" / "sampler" / "centre_half.yaml").write_text(CONFIG)
    env = {**os.environ, "PYTHONPATH": f"{tmp_path / 'code'}{os.pathsep}{REPO}"}
    common = [
        sys.executable,
        "-m",
        "tamp_ll.run",
        f"hydra.searchpath=[file://{tmp_path / 'conf'}]",
        "planner.max_samples_total=1500",
        "progress=false",
    ]
    solve = subprocess.run(
        [*common, "experiment=solve", "sampler=centre_half", "num_problems=2",
         f"hydra.run.dir={tmp_path / 'solve'}"],
        cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert solve.returncode == 0, solve.stderr[-2000:]
    records = [json.loads(line) for line in (tmp_path / "solve" / "metrics.jsonl").open()]
    assert {source for r in records for source in r["source_counts"]} == {"centre_half"}
    offline = subprocess.run(
        [*common, "experiment=offline", "offline.eval_samplers=[uniform,centre_half]",
         "offline.num_train_problems=2", "offline.num_eval_problems=2", "model.epochs=2",
         "aux_norm.num_problems=1", f"aux_norm.cache_dir={tmp_path / 'cache'}",
         f"hydra.run.dir={tmp_path / 'offline'}"],
        cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert offline.returncode == 0, offline.stderr[-2000:]
    table = (tmp_path / "offline" / "results.md").read_text()
    assert "| centre_half |" in table and "| uniform |" in table


FAILING = '''
"""A sampler that breaks after a few calls when asked to (a job that fails at run time)."""

from tamp_ll.samplers.uniform import UniformSampler


class BreakingSampler(UniformSampler):
    def __init__(self, fail: bool) -> None:
        self.fail, self.calls = fail, 0

    def sample(self, state, ground_op, rng):
        self.calls += 1
        if self.fail and self.calls > 50:
            raise RuntimeError("the sampler broke")
        return super().sample(state, ground_op, rng)
'''


def test_a_job_that_fails_at_run_time_does_not_stop_its_siblings(tmp_path):
    (tmp_path / "code").mkdir()
    (tmp_path / "code" / "breaking.py").write_text(FAILING)
    (tmp_path / "conf" / "sampler").mkdir(parents=True)
    (tmp_path / "conf" / "sampler" / "breaking.yaml").write_text(
        "_target_: breaking.BreakingSampler\nfail: false\n"
    )
    env = {**os.environ, "PYTHONPATH": f"{tmp_path / 'code'}{os.pathsep}{REPO}"}
    sweep = tmp_path / "sweep"
    proc = subprocess.run(
        [sys.executable, "-m", "tamp_ll.run", "-m", "experiment=solve", "sampler=breaking",
         "sampler.fail=true,false", "num_problems=2", "planner.max_samples_total=1000",
         "progress=false", f"hydra.searchpath=[file://{tmp_path / 'conf'}]",
         f"hydra.sweep.dir={sweep}"],
        cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert proc.returncode == 1
    assert "multirun: 1 of 2 jobs did not finish" in proc.stderr
    statuses = {
        p.name: json.loads((p / "run.json").read_text())["status"]
        for p in sweep.iterdir()
        if p.is_dir()
    }
    assert sorted(statuses.values()) == ["failed", "finished"]
    finished = next(p for p, s in statuses.items() if s == "finished")
    assert len((sweep / finished / "metrics.jsonl").read_text().splitlines()) == 2

"""`experiment=verify` on a lifelong run: its plans.jsonl (one line per solved stream problem,
written once across a kill and resume, the same for any worker count) and their replay."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from omegaconf import OmegaConf

from tamp_ll.config.loading import ConfigError
from tamp_ll.experiments import verify
from tamp_ll.experiments.common import RunContext
from tamp_ll.experiments.lifelong import STREAM
from tests.helpers.toy_experiments import toy_search_path

REPO = Path(__file__).resolve().parents[2]
# Uniform samples of the toy's Fill pass half the time; 8 samples per step leave some
# problems unsolved, so the plans file is not simply one line per problem.
TOY_STREAM = [
    "experiment=lifelong",
    "sampler=uniform",
    "lifelong.domains=[toy,toy_wide]",
    "lifelong.domain_order=fixed",
    "lifelong.problems_per_domain=6",
    "lifelong.update_every=3",
    "lifelong.forgetting_eval=true",
    "lifelong.forgetting_problems=2",
    "planner.max_samples_total=8",
    "planner.max_samples_per_step=4",
    "progress=false",
    "seed=0",
]


def tamp_ll(tmp: Path, *overrides: str, env: dict | None = None, check: bool = True):
    """`python -m tamp_ll.run` with the toy configs on the search path, in a subprocess."""
    cmd = [sys.executable, "-m", "tamp_ll.run", toy_search_path(tmp / "conf"), *overrides]
    proc = subprocess.run(
        cmd, cwd=REPO, capture_output=True, text=True, timeout=300,
        env={**os.environ, **(env or {})},
    )  # fmt: skip
    if check and proc.returncode != 0:
        raise AssertionError(f"exit {proc.returncode}:\n{proc.stderr[-3000:]}")
    return proc


def jsonl(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines()]


@pytest.fixture(scope="module")
def stream(tmp_path_factory) -> Path:
    tmp = tmp_path_factory.mktemp("verify_lifelong")
    run_dir = tmp / "stream"
    tamp_ll(tmp, *TOY_STREAM, f"hydra.run.dir={run_dir}")
    return run_dir


def verify_in_process(run_dir: Path, out: Path) -> dict:
    cfg = OmegaConf.create({"verify": {"run_dir": str(run_dir), "drift_seconds": 2.0}})
    verify.validate(cfg)
    out.mkdir()
    verify.run(cfg, RunContext(out, "test", 0))
    return json.loads((out / "verify.json").read_text())


def test_one_plan_per_solved_stream_problem_and_none_of_the_held_out_ones(stream):
    metrics = jsonl(stream / "metrics.jsonl")
    solved = [r["index"] for r in metrics if r["solved"]]
    assert 0 < len(solved) < 12  # the budget leaves some unsolved: a real filter
    plans = jsonl(stream / "plans.jsonl")
    assert [p["index"] for p in plans] == solved
    assert len(plans) == metrics[-1]["cumulative_solved"]
    by_index = {r["index"]: r for r in metrics}
    for plan in plans:
        record = by_index[plan["index"]]
        assert plan["domain_config"] == plan["domain"] == record["domain"]
        assert (plan["seed"], plan["stream"], plan["cycle"]) == (0, STREAM, record["cycle"])
        slots = 2 if plan["domain"] == "toy" else 3
        assert len(plan["steps"]) == slots and len(plan["init"]) == slots
        assert all(step["params"][0] >= 0.5 for step in plan["steps"])  # the toy's rule
    # Six held-out problems were planned (2 after block 0, 2 x 2 after block 1): none stored.
    assert sum(x["num_problems"] for x in jsonl(stream / "forgetting.jsonl")) == 6
    domains = json.loads((stream / "domains.json").read_text())
    assert sorted(domains) == ["toy", "toy_wide"]
    assert domains["toy_wide"]["num_slots"] == 3


def test_verify_replays_every_plan_in_its_own_domain(stream, tmp_path):
    report = verify_in_process(stream, tmp_path / "verify")
    plans = jsonl(stream / "plans.jsonl")
    assert [p["index"] for p in report["plans"]] == [p["index"] for p in plans]
    assert all(p["reexecuted"] and p["task_regenerated"] for p in report["plans"])
    assert all(p["max_drift_m"] == 0.0 and not p["physics"] for p in report["plans"])
    counts = {name: sum(p["domain"] == name for p in plans) for name in ("toy", "toy_wide")}
    assert {n: d["num_plans"] for n, d in report["domains"].items()} == counts
    assert all(d["reexecuted_rate"] == 1.0 for d in report["domains"].values())
    assert report["num_reexecuted"] == report["num_tasks_regenerated"] == len(plans)
    assert report["drift"] == verify.NO_PHYSICS
    table = (tmp_path / "verify" / "verify.md").read_text()
    assert f"Drift: {verify.NO_PHYSICS}." in table
    assert f"| toy_wide | {counts['toy_wide']} | 100% | 0.00 |" in table


def test_a_collected_job_folder_verifies_like_its_run(stream, tmp_path, monkeypatch):
    # The results store keeps plans.jsonl gzipped (when large) and domains.json beside it.
    from tamp_ll.analysis import results

    (job,) = results.discover(stream).jobs
    monkeypatch.setattr(results, "GZIP_ABOVE_BYTES", 0)  # gzip every .jsonl, as for a long run
    folder = results.copy_job(job, tmp_path)
    assert (folder / "plans.jsonl.gz").exists() and (folder / "domains.json").exists()
    assert not (folder / "plans.jsonl").exists()
    direct = verify_in_process(stream, tmp_path / "direct")
    collected = verify_in_process(folder, tmp_path / "collected")
    assert collected["plans"] == direct["plans"] and collected["domains"] == direct["domains"]


def test_verify_reports_a_tampered_plan_and_a_tampered_task(stream, tmp_path):
    run_dir = tmp_path / "tampered"
    shutil.copytree(stream, run_dir)
    plans = jsonl(run_dir / "plans.jsonl")
    plans[0]["steps"][1]["params"] = [0.25]  # below the toy's 0.5: the slot stays empty
    plans[-1]["init"][0][2][0] = 0.125  # not the state (seed, stream, index) generate
    (run_dir / "plans.jsonl").write_text("".join(json.dumps(p) + "\n" for p in plans))
    report = verify_in_process(run_dir, tmp_path / "verify")
    first, last = report["plans"][0], report["plans"][-1]
    assert (first["reexecuted"], first["failed_step"], first["failure"]) == (
        False,
        1,
        "different atoms",
    )
    assert last["task_regenerated"] is False
    assert report["num_reexecuted"] == len(plans) - 1
    name = first["domain"]
    expected = (report["domains"][name]["num_plans"] - 1) / report["domains"][name]["num_plans"]
    assert report["domains"][name]["reexecuted_rate"] == expected


def test_verify_refuses_a_lifelong_run_without_its_domains(stream, tmp_path):
    run_dir = tmp_path / "old"
    shutil.copytree(stream, run_dir)
    cfg = OmegaConf.create({"verify": {"run_dir": str(run_dir), "drift_seconds": 2.0}})
    (run_dir / "domains.json").write_text(json.dumps({"toy": {"_target_": "x"}}))
    with pytest.raises(ConfigError, match="domain config 'toy_wide' is not in"):
        verify.validate(cfg)
    (run_dir / "domains.json").unlink()
    with pytest.raises(ConfigError, match="has no domains.json"):
        verify.validate(cfg)


def test_two_workers_write_the_same_plans(stream, tmp_path):
    run_dir = tmp_path / "workers"
    tamp_ll(tmp_path, *TOY_STREAM, "lifelong.workers=2", f"hydra.run.dir={run_dir}")
    assert (run_dir / "plans.jsonl").read_bytes() == (stream / "plans.jsonl").read_bytes()
    assert (run_dir / "domains.json").read_bytes() == (stream / "domains.json").read_bytes()


@pytest.mark.parametrize("where", ["metrics", "plan"])
def test_killed_around_a_plan_and_resumed_writes_each_plan_once(where, stream, tmp_path):
    solved = [p["index"] for p in jsonl(stream / "plans.jsonl")]
    point = f"{where}:{solved[1]}"  # after the metrics line, or after the plan line too
    run_dir = tmp_path / "killed"
    killed = tamp_ll(
        tmp_path, *TOY_STREAM, f"hydra.run.dir={run_dir}", env={"TAMP_LL_FAULT": point},
        check=False,
    )  # fmt: skip
    assert killed.returncode == -9, killed.stderr[-2000:]
    assert len(jsonl(run_dir / "plans.jsonl")) == (2 if where == "plan" else 1)
    tamp_ll(tmp_path, *TOY_STREAM, f"hydra.run.dir={run_dir}", "resume=true")
    assert (run_dir / "plans.jsonl").read_bytes() == (stream / "plans.jsonl").read_bytes()


def test_resume_refuses_changed_domain_configs(stream, tmp_path):
    run_dir = tmp_path / "changed"
    shutil.copytree(stream, run_dir)
    domains = json.loads((run_dir / "domains.json").read_text())
    domains["toy"]["num_slots"] = 4
    (run_dir / "domains.json").write_text(json.dumps(domains))
    before = {p: p.read_bytes() for p in sorted(run_dir.rglob("*")) if p.is_file()}
    proc = tamp_ll(tmp_path, *TOY_STREAM, f"hydra.run.dir={run_dir}", "resume=true", check=False)
    # Refused before the run dir is touched (the resume check runs with the lock held).
    assert proc.returncode == 2 and "error: resume=true: the domain configs differ" in proc.stderr
    assert {p: p.read_bytes() for p in sorted(run_dir.rglob("*")) if p.is_file()} == before


def test_a_solve_run_stores_its_seed_and_stream_so_verify_regenerates_every_task(tmp_path):
    run_dir = tmp_path / "solve"
    tamp_ll(
        tmp_path, "experiment=solve", "domain=toy", "sampler=uniform", "num_problems=6",
        "planner.max_samples_total=8", "planner.max_samples_per_step=4", "progress=false",
        "seed=0", f"hydra.run.dir={run_dir}",
    )  # fmt: skip
    plans = jsonl(run_dir / "plans.jsonl")
    solved = [r["index"] for r in jsonl(run_dir / "metrics.jsonl") if r["solved"]]
    assert [p["index"] for p in plans] == solved and 0 < len(solved) < 6
    assert {(p["seed"], p["stream"]) for p in plans} == {(0, 0)}
    report = verify_in_process(run_dir, tmp_path / "verify")
    assert [p["task_regenerated"] for p in report["plans"]] == [True] * len(solved)
    assert all(p["reexecuted"] for p in report["plans"])

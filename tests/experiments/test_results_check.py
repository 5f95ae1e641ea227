"""results-check re-plans a committed job's prefix at this checkout and names what differs."""

import gzip
import json
import shutil
from pathlib import Path

from tamp_ll.analysis.results import discover
from tamp_ll.experiments import results_check

REPO = Path(__file__).resolve().parents[2]
JOB = next((REPO / "docs/results/lifelong_paper").glob("uniform_seed1_*"))


def test_a_committed_job_reproduces_and_a_changed_count_is_named(tmp_path):
    copy = shutil.copytree(JOB, tmp_path / "study" / JOB.name)
    (job,) = discover(tmp_path / "study").jobs
    planner = results_check.Planner()
    check = results_check.check_job("study", job, 1, planner)
    assert check.compared == 1 and check.reproduces and check.pinned
    metrics = copy / "metrics.jsonl.gz"
    records = results_check.read_jsonl(copy / "metrics.jsonl")
    samples = records[0]["num_samples"]
    records[0]["num_samples"] = samples + 1
    metrics.write_bytes(gzip.compress("".join(json.dumps(r) + "\n" for r in records).encode()))
    (job,) = discover(tmp_path / "study").jobs
    changed = results_check.check_job("study", job, 1, planner)
    assert planner.planned == 1  # the same prefix is planned once
    outcome = "solved" if records[0]["solved"] else "failed"
    domain = records[0]["domain"]
    assert changed.differ == (
        f"{domain} #0: {samples + 1:,} / {outcome} -> {samples:,} / {outcome}",
    )
    text = results_check.report([check, changed], 1, planner.planned, 1.0)
    assert "| study | 2 | 1 | 1 | 0 (0) | 0 |" in text
    assert f"- `study/{JOB.name}`: {changed.differ[0]}" in text

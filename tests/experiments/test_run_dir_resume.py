"""A resumed run's run.json names the process that now writes there."""

import json
import os

from tamp_ll.experiments.rundir import RUN_FILE, claim


def test_resume_records_the_new_process_pid(tmp_path):
    config = {"seed": 0, "experiment": "lifelong"}
    first = claim(tmp_path, config, "lifelong", 0, [], resumable=True)
    first.set_status("interrupted")
    first.release()
    record = json.loads((tmp_path / RUN_FILE).read_text())
    record["pid"] = 999_999_999  # the killed process
    (tmp_path / RUN_FILE).write_text(json.dumps(record))
    resumed = claim(tmp_path, config, "lifelong", 0, [], resume=True, resumable=True)
    resumed.release()
    after = json.loads((tmp_path / RUN_FILE).read_text())
    assert resumed.resumed and after["run_id"] == record["run_id"]
    assert after["pid"] == os.getpid() and after["status"] == "running"
    assert after["started"] == record["started"] and "resumed_at" in after
    # the code that started the run stays recorded beside the code that continues it
    assert after["code"] == record["code"] and set(after["resumed_code"]) == set(record["code"])
    assert set(record["code"]) == {"version", "commit", "dirty"}


def stale_run(path, config, *files: str) -> dict:
    """A run dir whose run.json says `running` while no process holds its lock."""
    first = claim(path, config, "lifelong", 0, [], resumable=True)
    first.release()  # the process was killed: its lock is gone, its status stays
    for name in files:
        (path / name).write_text("{}\n")
    return json.loads((path / RUN_FILE).read_text())


def test_a_stale_running_run_that_never_started_is_taken_over(tmp_path):
    config = {"seed": 0}
    old = stale_run(tmp_path, config)
    new = claim(tmp_path, config, "lifelong", 0, [], resumable=True)
    new.release()
    record = json.loads((tmp_path / RUN_FILE).read_text())
    assert record["status"] == "running" and record["run_id"] == new.run_id
    # a new run's record, not a resume of the old one
    assert not new.resumed and "resumed_at" not in record and record["started"] >= old["started"]


def test_a_stale_running_run_with_results_is_refused_unless_resumed(tmp_path):
    import pytest

    from tamp_ll.experiments.rundir import RunDirError

    config = {"seed": 0}
    old = stale_run(tmp_path, config, "metrics.jsonl")
    with pytest.raises(RunDirError, match="running, but its process is gone.*resume=true"):
        claim(tmp_path, config, "lifelong", 0, [], resumable=True)
    resumed = claim(tmp_path, config, "lifelong", 0, [], resume=True, resumable=True)
    resumed.release()
    assert resumed.resumed and resumed.run_id == old["run_id"]

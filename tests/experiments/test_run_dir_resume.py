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

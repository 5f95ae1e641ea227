"""push, lshape and suite_2d through the Hydra entry point, read back by the calibration table."""

import json
import subprocess
import sys
from pathlib import Path

from tamp_ll.analysis.calibration import markdown_table, read_rows

REPO = Path(__file__).resolve().parents[3]


def test_multirun_over_new_domains_and_calibration_table(tmp_path):
    cmd = [
        sys.executable,
        "-m",
        "tamp_ll.run",
        "-m",
        "experiment=solve",
        "domain=push,lshape,suite_2d",
        "sampler=uniform",
        "num_problems=3",
        "seed=0",
        "progress=false",
        "planner.max_samples_total=3000",
        f"hydra.sweep.dir={tmp_path}",
    ]
    proc = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    summaries = {}
    for path in tmp_path.rglob("summary.json"):
        summary = json.loads(path.read_text())
        summaries[summary["domain"]] = (summary, path.parent)
    assert set(summaries) == {"push", "lshape", "suite_2d"}
    for name in ("push", "lshape"):
        summary, run_dir = summaries[name]
        assert summary["num_solved"] == 3
        assert (run_dir / summary["plan_images"][0]).exists()
    _, suite_dir = summaries["suite_2d"]
    members = {"books", "cups", "boxes", "sticks", "blocks"}
    records = [json.loads(x) for x in (suite_dir / "metrics.jsonl").read_text().splitlines()]
    assert len(records) == 3 and {r["domain"] for r in records} <= members
    rows = read_rows(tmp_path)
    assert [r.domain for r in rows] == ["lshape", "push", "suite_2d"]
    table = markdown_table(rows)
    assert table.count("\n") == 4 and "| push | 3 | 100% |" in table

"""`mixture@competence` in experiment=offline: results that do not depend on offline.workers."""

import json
import subprocess
import sys
from pathlib import Path

from tests.helpers.toy_experiments import toy_search_path

REPO = Path(__file__).resolve().parents[2]
TINY = [
    "experiment=offline",
    "domain=toy",
    "offline.eval_samplers=[mixture@competence]",
    "offline.num_train_problems=6",
    "offline.num_eval_problems=12",  # two chunks of merge_every = 10
    "progress=false",
    "seed=0",
    "model.hidden_dim=32",
    "model.num_diffusion_steps=20",
    "model.candidate_batch_size=8",
    "model.epochs=20",
    "aux_norm.num_problems=2",
    "planner.max_samples_total=100",
    "planner.max_samples_per_step=10",
]


def offline(tmp: Path, name: str, *extra: str) -> Path:
    run_dir = tmp / name
    cmd = [sys.executable, "-m", "tamp_ll.run", toy_search_path(tmp / "conf"), *TINY,
           f"aux_norm.cache_dir={tmp / 'cache'}", f"hydra.run.dir={run_dir}", *extra]  # fmt: skip
    proc = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return run_dir


def test_competence_offline_results_do_not_depend_on_workers(tmp_path):
    serial = offline(tmp_path, "serial")
    parallel = offline(
        tmp_path, "parallel", "offline.workers=2", f"offline.bank_checkpoint={serial / 'bank.pt'}"
    )
    metrics = [
        [{k: v for k, v in json.loads(line).items() if k not in ("timings", "run_id")}
         for line in (d / "metrics_mixture@competence.jsonl").read_text().splitlines()]
        for d in (serial, parallel)
    ]  # fmt: skip
    assert metrics[0] == metrics[1] and len(metrics[0]) == 12
    evidence = [
        json.loads((d / "summary.json").read_text())["samplers"]["mixture@competence"]["domains"][
            "toy"
        ]["competence"]
        for d in (serial, parallel)
    ]
    assert evidence[0] == evidence[1]
    # Every counted call is in the evidence (the toy base spends one sample per call).
    calls = sum(row[0] + row[1] for row in evidence[0].values())
    assert calls == sum(r["num_samples_drawn"] for r in metrics[0])

"""A study's fits share one pool of workers across domains: the same banks, bit for bit."""

import subprocess
import sys
from pathlib import Path

import torch

REPO = Path(__file__).resolve().parents[2]
TINY_SUITE = [
    "experiment=offline", "domain=suite_2d", "offline.eval_samplers=[mixture,cd_mixture]",
    "offline.num_train_problems=2", "offline.max_train_attempts=40",
    "offline.num_eval_problems=1", "model.hidden_dim=32", "model.num_diffusion_steps=10",
    "model.epochs=5", "aux_norm.num_problems=1", "aux_norm.states_per_problem=10",
    "aux_norm.num_pairs=500", "planner.max_samples_total=2000", "progress=false", "seed=0",
]  # fmt: skip


def offline(tmp: Path, name: str, workers: int) -> Path:
    run_dir = tmp / name
    cmd = [sys.executable, "-m", "tamp_ll.run", *TINY_SUITE, f"offline.workers={workers}",
           f"aux_norm.cache_dir={tmp / name / 'cache'}", f"hydra.run.dir={run_dir}"]  # fmt: skip
    proc = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return run_dir


def leaves(value, prefix=""):
    """(path, value) of every leaf of a nested checkpoint."""
    if isinstance(value, dict):
        for key, item in value.items():
            yield from leaves(item, f"{prefix}.{key}")
    elif isinstance(value, list | tuple):
        for i, item in enumerate(value):
            yield from leaves(item, f"{prefix}[{i}]")
    else:
        yield prefix, value


def test_one_pool_for_every_domain_fits_the_banks_of_the_serial_path(tmp_path):
    serial, pooled = offline(tmp_path, "serial", 1), offline(tmp_path, "pooled", 2)
    # each domain's bank, and the cross-domain generic models of cd_mixture, in one pool
    names = sorted(p.name for p in (serial / "banks").glob("*.pt"))
    members = ["blocks", "books", "boxes", "cross_domain", "cups", "sticks"]
    assert names == [f"{n}.pt" for n in members]
    for name in names:
        a, b = (
            dict(leaves(torch.load(d / "banks" / name, weights_only=True)))
            for d in (serial, pooled)
        )
        assert a.keys() == b.keys() and any(torch.is_tensor(v) for v in a.values())
        for key, value in a.items():
            same = torch.equal(value, b[key]) if torch.is_tensor(value) else value == b[key]
            assert same, f"{name}{key}"

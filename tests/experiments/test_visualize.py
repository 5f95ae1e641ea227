"""experiment=visualize: summary keys, the figure, and the distance it reports."""

import json

import numpy as np
import pytest

from tamp_ll.config.loading import load_domain
from tamp_ll.experiments.visualize import COLLECT_STREAM, labelled_samples, mmd_rbf
from tests.experiments.test_run_cli import run_cli

KEYS = [
    ("samplers", "uniform", "valid_rate"),
    ("samplers", "uniform", "success_rate"),
    ("samplers", "learned_valid", "valid_rate"),
    ("samplers", "learned_valid", "success_rate"),
    ("samplers", "learned_success", "valid_rate"),
    ("samplers", "learned_success", "success_rate"),
    ("distance", "valid"),
    ("distance", "success"),
]


def test_mmd_is_zero_for_equal_sets_and_grows_with_separation():
    rng = np.random.default_rng(0)
    a = rng.uniform(0, 1, (200, 2))
    assert mmd_rbf(a, a, 0.1) == pytest.approx(0.0, abs=1e-9)
    near = mmd_rbf(a, a + 0.01, 0.1)
    far = mmd_rbf(a, a + 2.0, 0.1)
    assert near < 0.05 < far
    assert far == pytest.approx(
        np.sqrt(2 * (np.mean(np.exp(-np.sum((a[:, None] - a[None]) ** 2, axis=2) / 0.02)))),
        rel=1e-6,
    )


@pytest.mark.parametrize("domain", ["push", "lshape"])
def test_visualize_writes_figure_and_exact_summary_keys(domain, tmp_path):
    run_cli(
        "experiment=visualize",
        f"domain={domain}",
        "visualize.num_collect_problems=12",
        "visualize.num_eval_problems=3",
        "visualize.samples_per_eval_problem=4",
        "model.epochs=3",
        "model.num_diffusion_steps=10",
        f"hydra.run.dir={tmp_path}",
    )
    summary = json.loads((tmp_path / "summary.json").read_text())
    for path in KEYS:
        node = summary
        for key in path:
            node = node[key]
        assert isinstance(node, float) and node >= 0.0, path
    assert (tmp_path / summary["figure"]).read_bytes()[:4] == b"\x89PNG"
    observed = summary["observed"]
    assert observed["num_samples"] == 12 * 25
    # The summary's counts are those of the seeded labelled samples, recomputed here.
    data = labelled_samples(load_domain(domain), 0, 12, 25, COLLECT_STREAM, progress=False)
    assert observed["num_valid"] == int(data["valid"].sum())
    assert observed["num_success"] == int(data["success"].sum())
    assert observed["valid_fraction"] == pytest.approx(data["valid"].mean())


def test_visualize_rejects_domains_without_a_visualized_step(tmp_path):
    proc = run_cli("experiment=visualize", "domain=books", f"hydra.run.dir={tmp_path}", check=False)
    assert proc.returncode == 2
    assert "no visualized step" in proc.stderr.strip().splitlines()[0]

"""Shared experiment pieces: optional rendering, the summary's headline numbers."""

import numpy as np
import pytest

from tamp_ll.experiments.common import plan_problems, summarize
from tamp_ll.planning import PlannerConfig, SeSamEPlanner
from tamp_ll.samplers.uniform import UniformSampler
from tests.helpers.toy_domain import InOrderPlanner, ToyDomain


def test_a_domain_without_a_renderer_plans_without_pictures(tmp_path):
    domain = ToyDomain(2)
    assert not domain.can_render
    planner = SeSamEPlanner(
        domain, PlannerConfig(max_samples_per_step=5), backend=InOrderPlanner(2)
    )
    records, images = plan_problems(
        planner, domain, UniformSampler(), 0, range(3), 0, render_dir=tmp_path, render_plans=2,
        progress=False,
    )  # fmt: skip
    assert len(records) == 3 and images == [] and not list(tmp_path.iterdir())


def test_summary_charges_failures_b_in_samples_per_attempted_problem():
    timings = {p: 0.1 for p in ("task_planning_s", "sampling_s", "simulation_s", "bookkeeping_s")}
    timings["total_s"] = 0.4
    records = [
        {"solved": True, "num_samples": 100, "num_samples_drawn": 100, "timings": timings},
        {"solved": False, "num_samples": 1000, "num_samples_drawn": 1000, "timings": timings},
        {"solved": True, "num_samples": 300, "num_samples_drawn": 300, "timings": timings},
    ]
    summary = summarize(records, 1.0)
    assert summary["mean_samples_per_attempted"] == pytest.approx(1400 / 3)
    assert summary["mean_samples_per_solved"] == pytest.approx(200.0)
    assert summary["solve_rate"] == pytest.approx(2 / 3) and summary["total_samples"] == 1400
    assert np.isclose(summary["us_per_simulated_sample"], 1e6 * 0.3 / 1400)

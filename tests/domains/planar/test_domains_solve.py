"""Every planar domain, built from its config file: a seeded problem gets solved."""

import numpy as np
import pytest

from tamp_ll.domains.planar.blocks import BlocksDomain
from tamp_ll.domains.planar.books import BooksDomain
from tamp_ll.domains.planar.boxes import BoxesDomain
from tamp_ll.domains.planar.cups import CupsDomain
from tamp_ll.domains.planar.lshape import LShapeDomain
from tamp_ll.domains.planar.push import PushDomain
from tamp_ll.domains.planar.sticks import SticksDomain
from tamp_ll.domains.planar.world import MOVABLE
from tamp_ll.experiments.common import load_domain
from tamp_ll.planning.sesame import PlannerConfig, SeSamEPlanner
from tamp_ll.samplers.uniform import UniformSampler

PLANAR = {
    "books": BooksDomain,
    "cups": CupsDomain,
    "boxes": BoxesDomain,
    "sticks": SticksDomain,
    "blocks": BlocksDomain,
}
VISUALIZATION = {"push": PushDomain, "lshape": LShapeDomain}
PICK_AND_PLACE_STEPS = ["NavigateTo", "Pick", "NavigateTo", "Place"]


def from_config(name):
    domain = load_domain(name)
    assert type(domain) is {**PLANAR, **VISUALIZATION}[name] and domain.name == name
    return domain


def solve(domain, seed):
    task = domain.sample_task(np.random.default_rng(seed))
    result = SeSamEPlanner(domain, PlannerConfig()).solve(
        task, UniformSampler(), np.random.default_rng(100 + seed)
    )
    return task, result


@pytest.mark.parametrize("name", list(PLANAR))
def test_planar_problem_solved_with_four_steps_per_object(name):
    domain = from_config(name)
    task, result = solve(domain, seed=0)
    assert result.solved and result.num_samples < 5000
    objects = task.init.objects_of_type(MOVABLE)
    assert len(result.skeleton) == 4 * len(objects)
    assert [op.controller.name for op in result.skeleton] == PICK_AND_PLACE_STEPS * len(objects)
    assert task.goal <= domain.abstract(result.states[-1])


@pytest.mark.parametrize("name", list(VISUALIZATION))
def test_visualization_problem_solved(name):
    domain = from_config(name)
    task, result = solve(domain, seed=0)
    assert result.solved and result.num_samples < 1000 and len(result.skeleton) == 2
    first = result.skeleton[0]
    assert first == domain.visualized_step(task)
    # The plan's own first step is, by construction, valid and successful.
    assert domain.label(task, result.params[0]) == (True, True)


def test_render_draws_every_domain(tmp_path):
    for name in [*PLANAR, *VISUALIZATION]:
        domain = from_config(name)
        task = domain.sample_task(np.random.default_rng(0))
        path = tmp_path / f"{name}.png"
        domain.render(task.init, path)
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

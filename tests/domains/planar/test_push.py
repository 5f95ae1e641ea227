"""push: valid navigations reach the block, only those from below let the push succeed."""

import math

import numpy as np
import pytest

from tamp_ll.core import GroundAtom, Object, State, Task
from tamp_ll.domains.planar.push import (
    AT_GOAL,
    NAVIGATE_OP,
    PUSH_BLOCK,
    PUSH_GOAL,
    PUSH_OP,
    distances_into_goal,
)
from tamp_ll.domains.planar.world import NAV_MARGIN, REACHABLE, ROBOT, PlanarDomain
from tamp_ll.experiments.common import load_domain

BLOCK = Object("push_block", PUSH_BLOCK)
GOAL = Object("goal", PUSH_GOAL)


@pytest.fixture
def domain():
    return load_domain("push")


@pytest.fixture
def task():
    """Unit block at (10, 7); goal region 4 x 3 centred at (10, 11.5); robot far away."""
    state = State(
        {
            ROBOT: np.array([3.0, 16.0, 0.0, 1.0, 0.0]),
            BLOCK: PlanarDomain.rect(10.0, 7.0, 1.0, 1.0, 0.0),
            GOAL: PlanarDomain.rect(10.0, 11.5, 4.0, 3.0, 0.0),
        }
    )
    return Task(state, frozenset({GroundAtom(AT_GOAL, (BLOCK, GOAL))}), "push")


def nav_to(point):
    """NavigateTo params that put the robot at `point` (the block is a unit square at (10, 7))."""
    scale = 0.5 + NAV_MARGIN
    return np.array([(point[0] - 10.0) / scale, (point[1] - 7.0) / scale])


def test_navigation_from_below_is_valid_and_successful(domain, task):
    assert domain.label(task, nav_to((10.0, 3.5))) == (True, True)
    assert domain.label(task, nav_to((10.5, 3.5))) == (True, True)  # slightly off-axis


def test_navigation_from_the_side_or_above_is_valid_but_not_successful(domain, task):
    for point in ((6.5, 7.0), (13.5, 7.0), (10.0, 10.5), (7.5, 4.5)):
        assert domain.label(task, nav_to(point)) == (True, False), point


def test_unreachable_target_is_neither(domain, task):
    assert domain.label(task, np.array([1.0, 1.0])) == (False, False)  # 6 from the block
    assert domain.label(task, nav_to((10.0, 7.5))) == (False, False)  # robot on the block


def test_push_moves_block_and_robot_along_the_heading(domain, task):
    below = domain.step(task.init, NAVIGATE_OP.ground([BLOCK]), nav_to((10.0, 3.5)))
    assert below is not None and GroundAtom(REACHABLE, (BLOCK,)) in domain.abstract(below)
    assert below[ROBOT][2] == pytest.approx(math.pi / 2)
    push = PUSH_OP.ground([BLOCK, GOAL])
    after = domain.step(below, push, np.array([4.5]))
    assert after is not None
    np.testing.assert_allclose(after[BLOCK][:2], [10.0, 11.5], atol=1e-12)
    np.testing.assert_allclose(after[ROBOT][:2], [10.0, 8.0], atol=1e-12)
    assert after[BLOCK][4] == 0.0  # the block's yaw stays fixed
    assert push.add_effects <= domain.abstract(after)
    short = domain.step(below, push, np.array([2.0]))
    assert short is not None and not push.add_effects <= domain.abstract(short)
    # Aux signals: the intended centre, in the world and in the goal's frame.
    aux = domain.aux_signals(below, push, np.array([4.5]))
    np.testing.assert_allclose(aux, [10.0, 11.5, 0.0, 0.0], atol=1e-12)


def test_push_window_matches_the_goal_geometry(task):
    # From below, the unit block is inside the 3-long goal for distances 3.5 to 5.5.
    low, high = distances_into_goal(task.init[BLOCK], task.init[GOAL], math.pi / 2)
    assert low == pytest.approx(3.5, abs=1e-5) and high == pytest.approx(5.5, abs=1e-5)
    assert distances_into_goal(task.init[BLOCK], task.init[GOAL], 0.0) is None


def test_uniform_navigations_are_mostly_valid_and_rarely_successful(domain):
    rng = np.random.default_rng(0)
    labels = []
    for _ in range(10):
        task = domain.sample_task(rng)
        labels += [domain.label(task, rng.uniform(-1.0, 1.0, 2)) for _ in range(40)]
    valid = np.mean([v for v, _ in labels])
    success = np.mean([s for _, s in labels])
    assert all(v or not s for v, s in labels)
    assert 0.3 < valid < 0.8 and 0.01 < success < 0.5 * valid

"""lshape: the block fits either arm, but only some placements leave room for the bar."""

import itertools

import numpy as np
import pytest

from tamp_ll.core import GroundAtom, Object, State, Task
from tamp_ll.domains.planar.lshape import (
    FIRST_PLACED,
    LSHAPE_BAR,
    LSHAPE_BLOCK,
    LSHAPE_CONTAINER,
    PLACE_BAR_OP,
    PLACE_BLOCK_OP,
    free_center_exists,
)
from tamp_ll.domains.planar.world import IN, PlanarDomain
from tamp_ll.experiments.common import load_domain

BLOCK = Object("block", LSHAPE_BLOCK)
BAR = Object("bar", LSHAPE_BAR)
L_CONTAINER = Object("lshape", LSHAPE_CONTAINER)


@pytest.fixture
def domain():
    return load_domain("lshape")


@pytest.fixture
def task():
    """L with bounding box x in [7, 13], y in [6.25, 13.75], arms 1.5 thick: the long arm is
    x in [7, 8.5], the short arm y in [6.25, 7.75]. Unit block, 0.8 x 4.8 bar on the floor."""
    container = np.append(PlanarDomain.rect(10.0, 10.0, 6.0, 7.5, 0.0), 1.5)
    state = State(
        {
            L_CONTAINER: container,
            BLOCK: PlanarDomain.rect(3.0, 3.0, 1.0, 1.0, 0.0),
            BAR: PlanarDomain.rect(3.0, 12.0, 0.8, 4.8, 0.0),
        }
    )
    goal = frozenset({GroundAtom(IN, (BLOCK, L_CONTAINER)), GroundAtom(IN, (BAR, L_CONTAINER))})
    return Task(state, goal, "lshape")


def params_at(x, y):
    """PlaceAt params for a world centre in the fixture's container."""
    return np.array([(x - 7.0) / 6.0, (y - 6.25) / 7.5])


def test_block_in_the_short_arm_is_valid_and_successful(domain, task):
    assert domain.label(task, params_at(11.0, 7.0)) == (True, True)
    assert domain.label(task, params_at(12.5, 6.75)) == (True, True)  # its far corner


def test_block_blocking_the_long_arm_is_valid_but_not_successful(domain, task):
    # Mid-arm it leaves 3.25 above and below; the bar needs 4.8.
    assert domain.label(task, params_at(7.75, 10.0)) == (True, False)
    # Near the top it leaves room below for the bar.
    assert domain.label(task, params_at(7.75, 13.0)) == (True, True)


def test_block_outside_the_l_is_neither(domain, task):
    assert domain.label(task, params_at(11.0, 11.0)) == (False, False)  # in the notch
    assert domain.label(task, params_at(8.5, 10.0)) == (False, False)  # sticks out of the arm


def test_bar_fits_only_the_long_arm(domain, task):
    state = task.init
    bar_op = PLACE_BAR_OP.ground([BAR, L_CONTAINER])
    assert domain.step(state, bar_op, params_at(7.75, 10.0)) is not None
    assert domain.step(state, bar_op, params_at(11.0, 7.0)) is None
    # The bar waits for the block: PlaceBar needs FirstPlaced.
    assert GroundAtom(FIRST_PLACED, ()) not in domain.abstract(state)
    assert GroundAtom(FIRST_PLACED, ()) in bar_op.preconditions


def test_success_label_agrees_with_a_grid_over_the_bar_params(domain):
    rng = np.random.default_rng(3)
    grid = [np.array(p) for p in itertools.product(np.linspace(0, 1, 61), repeat=2)]
    checked = {True: 0, False: 0}
    for _ in range(4):
        task = domain.sample_task(rng)
        for _ in range(60):
            params = rng.uniform(0.0, 1.0, 2)
            valid, success = domain.label(task, params)
            if not valid:
                continue
            placed = domain.step(task.init, domain.visualized_step(task), params)
            bar_op = PLACE_BAR_OP.ground([BAR, task.init.objects_of_type(LSHAPE_CONTAINER)[0]])
            by_grid = any(domain.step(placed, bar_op, p) is not None for p in grid)
            if by_grid:  # the grid only under-approximates the exact answer
                assert success
            checked[success] += 1
            if checked[True] >= 3 and checked[False] >= 3:
                return
    assert checked[True] and checked[False]


def test_free_center_exists_is_exact_on_boxes():
    box = (0.0, 1.0, 0.0, 1.0)
    assert free_center_exists(box, [])
    assert not free_center_exists(box, [(-0.1, 1.1, -0.1, 1.1)])
    assert free_center_exists(box, [(0.0, 1.1, -0.1, 1.1)])  # open box: x = 0 stays free
    assert not free_center_exists(box, [(-0.1, 0.6, -0.1, 1.1), (0.5, 1.1, -0.1, 1.1)])
    assert free_center_exists(box, [(-0.1, 0.5, -0.1, 1.1), (0.5, 1.1, -0.1, 1.1)])
    assert not free_center_exists((0.0, -1.0, 0.0, 1.0), [])  # empty box


def test_visualized_step_and_aux_signals(domain, task):
    step = domain.visualized_step(task)
    assert step.operator == PLACE_BLOCK_OP and step.objects == (BLOCK, L_CONTAINER)
    aux = domain.aux_signals(task.init, step, params_at(11.0, 7.0))
    np.testing.assert_allclose(aux, [11.0, 7.0, 1.0, -3.0], atol=1e-12)
    assert domain.features(task.init, step.objects).shape == (6 + 7,)

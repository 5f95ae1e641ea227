"""NavigateTo / Pick / Place on hand-built states: each success and failure rule."""

import math

import numpy as np
import pytest

from tamp_ll.core import GroundAtom, Object, State
from tamp_ll.domains.planar import geometry as geo
from tamp_ll.domains.planar.books import BOOK, SHELF
from tamp_ll.domains.planar.world import (
    HAND_EMPTY,
    HOLDING,
    IN,
    NAV_MARGIN,
    OBSTACLE,
    ON_FLOOR,
    OPERATORS,
    REACHABLE,
    ROBOT,
    PlanarDomain,
)
from tamp_ll.experiments.common import load_domain

NAV, PICK, PLACE = OPERATORS
BOOK0, BOOK1 = Object("book0", BOOK), Object("book1", BOOK)
SHELF0 = Object("shelf", SHELF)
OBST = Object("obstacle0", OBSTACLE)
rect = PlanarDomain.rect


@pytest.fixture
def domain():
    return load_domain("books")


def robot(x, y, yaw=0.0, hand_empty=1.0, extension=0.0):
    return np.array([x, y, yaw, hand_empty, extension])


def floor_state(extra=None):
    """Robot at (5, 10) facing +x; a unit book at (8, 10); the shelf far right."""
    data = {
        ROBOT: robot(5.0, 10.0),
        BOOK0: rect(8.0, 10.0, 1.0, 1.0, 0.0),
        SHELF0: rect(16.0, 10.0, 4.0, 6.0, 0.0),
    }
    data.update(extra or {})
    return State(data)


def holding_state(extra=None):
    """Robot at (10, 10) facing +x with a unit book held at its tip (13, 10)."""
    held = rect(13.0, 10.0, 1.0, 1.0, 0.0)
    held[5] = 1.0
    data = {
        ROBOT: robot(10.0, 10.0, 0.0, 0.0, 0.5),
        BOOK0: held,
        SHELF0: rect(15.0, 10.0, 4.0, 6.0, 0.0),
    }
    data.update(extra or {})
    return State(data)


def nav_params_to(state, obj, point):
    """Invert NavigateTo's normalization for an axis-aligned object."""
    x, y, w, l = state[obj][:4]
    return np.array([(point[0] - x) / (w / 2 + NAV_MARGIN), (point[1] - y) / (l / 2 + NAV_MARGIN)])


# ----- NavigateTo ---------------------------------------------------------------------
def test_navigate_moves_robot_to_target_facing_object(domain):
    state = floor_state({ROBOT: robot(3.0, 3.0, 1.0)})
    params = nav_params_to(state, BOOK0, (5.0, 10.0))
    after = domain.step(state, NAV.ground([BOOK0]), params)
    assert after is not None
    np.testing.assert_allclose(after[ROBOT][:3], [5.0, 10.0, 0.0], atol=1e-12)
    assert GroundAtom(REACHABLE, (BOOK0,)) in domain.abstract(after)


def test_navigate_fails_on_collision_and_outside_room(domain):
    blocked = floor_state({OBST: rect(5.0, 11.0, 1.0, 1.0, 0.0)})
    params = nav_params_to(blocked, BOOK0, (5.0, 10.0))
    assert domain.step(blocked, NAV.ground([BOOK0]), params) is None
    near_wall = floor_state({BOOK0: rect(2.0, 10.0, 1.0, 1.0, 0.0)})
    outside = nav_params_to(near_wall, BOOK0, (1.0, 10.0))  # disc would cross the wall
    assert domain.step(near_wall, NAV.ground([BOOK0]), outside) is None
    # The robot disc may not overlap the target object itself.
    assert (
        domain.step(
            floor_state(), NAV.ground([BOOK0]), nav_params_to(floor_state(), BOOK0, (6.0, 10.0))
        )
        is None
    )


def test_navigate_carries_the_held_object_rigidly(domain):
    state = holding_state({SHELF0: rect(10.0, 3.0, 4.0, 2.0, 0.0)})
    # Drive to (4, 4) facing the shelf centre (10, 3).
    params = nav_params_to(state, SHELF0, (4.0, 4.0))
    after = domain.step(state, NAV.ground([SHELF0]), params)
    assert after is not None
    yaw = math.atan2(3.0 - 4.0, 10.0 - 4.0)
    np.testing.assert_allclose(after[ROBOT][:3], [4.0, 4.0, yaw], atol=1e-12)
    # The book stays 3 units ahead of the robot centre, turned with it.
    np.testing.assert_allclose(after[BOOK0][:2], np.array([4.0, 4.0]) + 3.0 * geo.heading(yaw))
    assert after[BOOK0][4] == pytest.approx(yaw)


def test_navigate_fails_when_carried_object_would_collide(domain):
    # Driving to (10, 4) facing the shelf at (19, 4) puts the held book at (13, 4).
    clear = holding_state({SHELF0: rect(19.0, 4.0, 1.0, 4.0, 0.0)})
    params = nav_params_to(clear, SHELF0, (10.0, 4.0))
    assert domain.step(clear, NAV.ground([SHELF0]), params) is not None
    blocked = clear.with_updates({OBST: rect(13.0, 4.0, 1.0, 1.0, 0.0)})
    assert domain.step(blocked, NAV.ground([SHELF0]), params) is None


# ----- Pick ---------------------------------------------------------------------------
def test_pick_succeeds_with_tip_inside_and_holds_object(domain):
    after = domain.step(floor_state(), PICK.ground([BOOK0]), np.array([0.5, 0.0]))
    assert after is not None
    assert after[BOOK0][5] == 1.0 and after[ROBOT][3] == 0.0 and after[ROBOT][4] == 0.5
    atoms = domain.abstract(after)
    assert GroundAtom(HOLDING, (BOOK0,)) in atoms
    assert GroundAtom(HAND_EMPTY, ()) not in atoms and GroundAtom(ON_FLOOR, (BOOK0,)) not in atoms


def test_pick_rotates_object_about_tip(domain):
    after = domain.step(floor_state(), PICK.ground([BOOK0]), np.array([0.3, math.pi / 2]))
    assert after is not None
    tip = np.array([7.6, 10.0])
    np.testing.assert_allclose(
        after[BOOK0][:2], tip + geo.rotation(math.pi / 2) @ (np.array([8.0, 10.0]) - tip)
    )
    assert after[BOOK0][4] == pytest.approx(math.pi / 2)


def test_pick_fails_when_tip_misses_object(domain):
    # Tip at 7 + 2e: the book spans x in [7.5, 8.5].
    assert domain.step(floor_state(), PICK.ground([BOOK0]), np.array([0.1, 0.0])) is None
    assert domain.step(floor_state(), PICK.ground([BOOK0]), np.array([0.9, 0.0])) is None


def test_pick_fails_when_gripper_hits_another_object(domain):
    state = floor_state({OBST: rect(7.2, 10.0, 0.3, 0.3, 0.0)})
    assert domain.step(state, PICK.ground([BOOK0]), np.array([0.5, 0.0])) is None


def test_pick_fails_when_rotated_object_hits_robot(domain):
    long_book = rect(9.0, 10.0, 3.0, 0.5, 0.0)  # spans x in [7.5, 10.5]
    state = floor_state({BOOK0: long_book})
    assert domain.step(state, PICK.ground([BOOK0]), np.array([0.3, 0.0])) is not None
    # Half a turn about the tip (7.6, 10) swings the book back over the robot disc.
    assert domain.step(state, PICK.ground([BOOK0]), np.array([0.3, math.pi])) is None


def test_pick_needs_an_empty_hand(domain):
    state = holding_state({BOOK1: rect(13.5, 13.0, 1.0, 1.0, 0.0)})
    assert domain.step(state, PICK.ground([BOOK1]), np.array([0.5, 0.0])) is None


# ----- Place --------------------------------------------------------------------------
def test_place_inside_shelf_succeeds(domain):
    # Shelf spans x in [13, 17]; extension 1 moves the book 1 unit ahead, to x in [13.5, 14.5].
    after = domain.step(holding_state(), PLACE.ground([BOOK0, SHELF0]), np.array([1.0]))
    assert after is not None
    np.testing.assert_allclose(after[BOOK0][:2], [14.0, 10.0])
    assert after[BOOK0][5] == 0.0 and after[ROBOT][3] == 1.0 and after[ROBOT][4] == 0.0
    assert GroundAtom(IN, (BOOK0, SHELF0)) in domain.abstract(after)


def test_place_fails_when_object_sticks_out_of_shelf(domain):
    # Extension 0.5 leaves the book at x in [12.5, 13.5], half outside the shelf.
    assert domain.step(holding_state(), PLACE.ground([BOOK0, SHELF0]), np.array([0.5])) is None


def test_place_fails_on_collision_with_object_already_in_shelf(domain):
    state = holding_state({BOOK1: rect(14.6, 10.0, 0.5, 2.0, 0.0)})
    assert domain.step(state, PLACE.ground([BOOK0, SHELF0]), np.array([1.0])) is None
    # Further back there is room: x in [13.1, 14.1] clears book1 (x >= 14.35).
    assert domain.step(state, PLACE.ground([BOOK0, SHELF0]), np.array([0.8])) is not None


def test_aux_signal_dimensions_and_values(domain):
    state = floor_state()
    nav = domain.aux_signals(state, NAV.ground([BOOK0]), nav_params_to(state, BOOK0, (5.0, 10.0)))
    assert nav.shape == (7,)
    # Target (5, 10) is 2.5 from the book's nearest edge point (7.5, 10) -> local (-0.5, 0).
    np.testing.assert_allclose(nav, [2.5, -0.5, 0.0, 5.0, 10.0, -3.0, 0.0], atol=1e-12)
    pick = domain.aux_signals(state, PICK.ground([BOOK0]), np.array([0.5, 1.0]))
    np.testing.assert_allclose(pick, [8.0, 10.0, 0.0, 0.0], atol=1e-12)
    place = domain.aux_signals(holding_state(), PLACE.ground([BOOK0, SHELF0]), np.array([1.0]))
    np.testing.assert_allclose(place, [14.0, 10.0, -1.0, 0.0], atol=1e-12)


def test_features_are_robot_payload_then_operator_objects(domain):
    empty = domain.features(floor_state(), [BOOK0])
    np.testing.assert_allclose(empty[:5], floor_state()[ROBOT])
    np.testing.assert_allclose(empty[5:10], 0.0)  # nothing carried
    np.testing.assert_allclose(empty[10:], floor_state()[BOOK0])
    turned = holding_state().with_updates({ROBOT: robot(10.0, 10.0, math.pi / 2, 0.0, 0.5)})
    turned = turned.with_updates({BOOK0: np.array([10.0, 13.0, 1.0, 1.0, math.pi / 2 + 0.3, 1.0])})
    carrying = domain.features(turned, [SHELF0])
    assert carrying.shape == (16,)
    # The book is 3 ahead of the robot, turned 0.3 from its heading, size 1 x 1.
    np.testing.assert_allclose(carrying[5:10], [3.0, 0.0, 0.3, 1.0, 1.0], atol=1e-12)

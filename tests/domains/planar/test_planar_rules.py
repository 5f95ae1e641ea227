"""Cups, boxes, sticks and blocks: each domain's own rule on hand-built states."""

import math

import numpy as np
import pytest

from tamp_ll.core import GroundAtom, Object, State
from tamp_ll.domains.planar import geometry as geo
from tamp_ll.domains.planar.blocks import BIN, BLOCK
from tamp_ll.domains.planar.books import BOOK
from tamp_ll.domains.planar.boxes import BOX, TRAY
from tamp_ll.domains.planar.cups import CUP, CUPBOARD
from tamp_ll.domains.planar.sticks import STICK, STICK_CONTAINER
from tamp_ll.domains.planar.world import IN, NAV_MARGIN, OPERATORS, ROBOT, PlanarDomain
from tamp_ll.experiments.common import load_domain

NAV, PICK, PLACE = OPERATORS
rect = PlanarDomain.rect


def robot(x, y, yaw=0.0, hand_empty=1.0, extension=0.0):
    return np.array([x, y, yaw, hand_empty, extension])


def held(x, y, w, l, yaw):
    vec = rect(x, y, w, l, yaw)
    vec[5] = 1.0
    return vec


def place(domain, state, obj, container, extension):
    return domain.step(state, PLACE.ground([obj, container]), np.array([extension]))


# ----- cups: handle edge and holding angle ----------------------------------------------
CUP0 = Object("cup0", CUP)
CUPBOARD0 = Object("cupboard", CUPBOARD)


def cup_state(robot_vec, cup_yaw=0.0):
    """A unit cup at (8, 10), handle on its local +x edge; the cupboard on the left wall."""
    return State(
        {
            ROBOT: robot_vec,
            CUP0: rect(8.0, 10.0, 1.0, 1.0, cup_yaw),
            CUPBOARD0: rect(1.0, 10.0, 2.0, 6.0, 0.0),
        }
    )


def pick_cup(state, extension, theta):
    return load_domain("cups").step(state, PICK.ground([CUP0]), np.array([extension, theta]))


def test_cup_picked_across_its_handle_with_small_angle():
    # Robot right of the cup facing -x: tip at 9 - 2e, the handle edge at x = 8.5.
    state = cup_state(robot(11.0, 10.0, math.pi))
    after = pick_cup(state, 0.3, 0.2)  # tip at 8.4: 0.1 behind the handle
    assert after is not None and after[CUP0][5] == 1.0
    assert pick_cup(state, 0.3, -0.5) is not None  # |theta| = 0.5 < pi/6


def test_cup_held_at_a_large_angle_fails():
    state = cup_state(robot(11.0, 10.0, math.pi))
    assert pick_cup(state, 0.3, 1.0) is None
    assert pick_cup(state, 0.3, -math.pi / 2) is None


def test_cup_grasped_away_from_its_handle_fails():
    # From the left the gripper crosses the -x edge: never allowed, wherever the tip ends.
    left = cup_state(robot(5.0, 10.0, 0.0))
    for extension in (0.3, 0.5, 0.7):  # tip at 7.6, 8.0, 8.4 (the last inside the band)
        assert pick_cup(left, extension, 0.0) is None
    # A book of the same size in the same place is picked: it is the cup's rule.
    book = Object("book0", BOOK)
    books_state = State({ROBOT: left[ROBOT], book: left[CUP0]})
    assert (
        load_domain("books").step(books_state, PICK.ground([book]), np.array([0.5, 0.0]))
        is not None
    )
    # Across the handle but with the tip too deep inside the cup (0.4 behind the edge).
    assert pick_cup(cup_state(robot(11.0, 10.0, math.pi)), 0.45, 0.0) is None


def test_cup_handle_turns_with_the_cup():
    # Turned a quarter, the handle faces +y: the robot above, facing down, may pick it.
    above = cup_state(robot(8.0, 13.0, -math.pi / 2), cup_yaw=math.pi / 2)
    assert pick_cup(above, 0.3, 0.0) is not None
    beside = cup_state(robot(11.0, 10.0, math.pi), cup_yaw=math.pi / 2)
    assert pick_cup(beside, 0.3, 0.0) is None


def test_cup_navigation_aux_refers_to_the_handle():
    state = cup_state(robot(3.0, 3.0))
    # Target (5, 10): local (-3, 0); the nearest handle point is (0.5, 0), 3.5 away.
    params = np.array([-3.0 / (0.5 + NAV_MARGIN), 0.0])
    aux = load_domain("cups").aux_signals(state, NAV.ground([CUP0]), params)
    np.testing.assert_allclose(aux, [3.5, 0.5, 0.0, 5.0, 10.0, -3.0, 0.0], atol=1e-12)


def test_generated_cupboard_is_flush_with_a_wall_and_handles_are_clear():
    domain = load_domain("cups")
    for seed in range(10):
        task = domain.sample_task(np.random.default_rng(seed))
        corners = geo.rect_corners(*task.init[CUPBOARD0][:5])
        for axis_coords in (corners[:, 0], corners[:, 1]):
            on_low = np.isclose(axis_coords, 0.0, atol=1e-6).sum()
            on_high = np.isclose(axis_coords, geo.ROOM_SIZE, atol=1e-6).sum()
            if on_low == 2 or on_high == 2:
                break
        else:
            pytest.fail(f"seed {seed}: cupboard not against a wall: {corners}")
        assert geo.polygon_in_room(corners)
        cups = task.init.objects_of_type(CUP)
        assert 4 <= len(cups) <= 5
        for cup in cups:
            zone = domain.approach_zone(CUP, task.init[cup])
            assert geo.polygon_in_room(zone)


# ----- boxes: centre in an end pocket ---------------------------------------------------
BOX0 = Object("box0", BOX)
TRAY0 = Object("tray", TRAY)


def tray_state(box_x):
    """Tray along world x (x in [4, 16], y in [8, 12]); pockets x in [4, 6.5] and [13.5, 16].

    The robot below it faces +y holding a 1 x 1 box 3 ahead (extension 0.5); placing at
    extension 1 puts the box's centre at (box_x, 8.5).
    """
    return State(
        {
            ROBOT: robot(box_x, 4.5, math.pi / 2, 0.0, 0.5),
            BOX0: held(box_x, 7.5, 1.0, 1.0, 0.0),
            TRAY0: rect(10.0, 10.0, 4.0, 12.0, math.pi / 2),
        }
    )


def test_box_with_centre_in_a_pocket_is_in_the_tray():
    domain = load_domain("boxes", pocket_length=2.5)
    for x in (5.0, 15.0):
        after = place(domain, tray_state(x), BOX0, TRAY0, 1.0)
        assert after is not None
        np.testing.assert_allclose(after[BOX0][:2], [x, 8.5])
        assert GroundAtom(IN, (BOX0, TRAY0)) in domain.abstract(after)


def test_box_outside_the_pockets_fails_even_inside_the_tray():
    domain = load_domain("boxes", pocket_length=2.5)
    assert place(domain, tray_state(10.0), BOX0, TRAY0, 1.0) is None  # middle of the tray
    assert place(domain, tray_state(7.0), BOX0, TRAY0, 1.0) is None  # 0.5 past the pocket
    assert place(domain, tray_state(5.0), BOX0, TRAY0, 0.2) is None  # centre short of it
    # The default rule (whole object inside) would accept the middle of the tray.
    moved = tray_state(10.0).with_updates({BOX0: rect(10.0, 9.0, 1.0, 1.0, 0.0)})
    assert PlanarDomain.contains(domain, moved, BOX0, TRAY0)
    assert not domain.contains(moved, BOX0, TRAY0)


def test_tray_navigation_aux_refers_to_the_nearer_pocket():
    domain = load_domain("boxes", pocket_length=2.5)
    state = tray_state(10.0)
    # Target in the tray's frame (3, 4): nearer pocket spans y in [3.5, 6], nearest (2, 4).
    nav_params = np.array([3.0 / (2.0 + NAV_MARGIN), 4.0 / (6.0 + NAV_MARGIN)])
    aux = domain.aux_signals(state, NAV.ground([TRAY0]), nav_params)
    np.testing.assert_allclose(aux[:3], [1.0, 2.0, 4.0], atol=1e-12)
    np.testing.assert_allclose(aux[5:], [3.0, 4.0], atol=1e-12)


# ----- sticks: wholly inside, hence aligned --------------------------------------------
STICK0 = Object("stick0", STICK)
CONT0 = Object("stick_container", STICK_CONTAINER)


def stick_state(stick_yaw):
    """Container along world x (x in [5.5, 14.5], y in [8, 12]); a 0.5 x 5 stick held at
    (10, 8.5) by a robot below facing +y; extension 1 moves it to (10, 9.5)."""
    return State(
        {
            ROBOT: robot(10.0, 5.0, math.pi / 2, 0.0, 0.5),
            STICK0: held(10.0, 8.5, 0.5, 5.0, stick_yaw),
            CONT0: rect(10.0, 10.0, 4.0, 9.0, math.pi / 2),
        }
    )


def test_aligned_stick_fits_in_the_container():
    domain = load_domain("sticks")
    for yaw in (math.pi / 2, -math.pi / 2, math.pi / 2 + 0.3):  # aligned, or nearly
        after = place(domain, stick_state(yaw), STICK0, CONT0, 1.0)
        assert after is not None
        assert GroundAtom(IN, (STICK0, CONT0)) in domain.abstract(after)


def test_stick_across_the_container_fails():
    domain = load_domain("sticks")
    assert place(domain, stick_state(0.0), STICK0, CONT0, 1.0) is None  # across
    assert place(domain, stick_state(math.pi / 4), STICK0, CONT0, 1.0) is None  # diagonal


# ----- blocks: the whole block inside the bin ------------------------------------------
BLOCK0 = Object("block0", BLOCK)
BIN0 = Object("bin", BIN)


def block_state(block_yaw):
    """Bin [8, 12]^2; a 0.4 block held at (10, 7.5); extension e puts it at 7.5 + 2(e - 0.5)."""
    return State(
        {
            ROBOT: robot(10.0, 4.5, math.pi / 2, 0.0, 0.5),
            BLOCK0: held(10.0, 7.5, 0.4, 0.4, block_yaw),
            BIN0: rect(10.0, 10.0, 4.0, 4.0, 0.0),
        }
    )


def test_block_fully_inside_the_bin_passes():
    domain = load_domain("blocks")
    for yaw in (0.0, math.pi / 4):
        after = place(domain, block_state(yaw), BLOCK0, BIN0, 1.0)  # centre (10, 8.5)
        assert after is not None
        assert GroundAtom(IN, (BLOCK0, BIN0)) in domain.abstract(after)


def test_block_with_one_corner_outside_the_bin_fails():
    domain = load_domain("blocks")
    # Turned 45 degrees at (10, 8.2): only the bottom corner (y = 7.92) is outside.
    state = block_state(math.pi / 4)
    corners = geo.rect_corners(10.0, 8.2, 0.4, 0.4, math.pi / 4)
    assert (corners[:, 1] < 8.0).sum() == 1
    assert place(domain, state, BLOCK0, BIN0, 0.85) is None
    assert place(domain, block_state(0.0), BLOCK0, BIN0, 0.75) is None  # straddles the edge

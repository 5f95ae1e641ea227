"""Hand-built geometry cases of OnTop, Inside, Under and NextTo: one true, one false each."""

import numpy as np
import pytest

from tamp_ll.domains.household import bodies
from tamp_ll.domains.household import geometry as geo
from tamp_ll.domains.household.catalog import (
    BED,
    BOOK,
    SHELF,
    SHOE,
    SINK,
    STORAGE_BOX,
    SUITCASE,
    TABLE,
)
from tamp_ll.domains.household.world import HouseholdDomain

from .helpers import resting, state_of

TABLE_SIZE = (0.6, 1.0, 0.75)
BOOK_SIZE = (0.24, 0.16, 0.04)


@pytest.fixture(scope="module")
def domain():
    return HouseholdDomain(settle_steps=240)


def test_on_top_of_a_table_needs_the_bottom_on_the_top_face(domain):
    table = resting(TABLE, "table", (0.5, 0.5), TABLE_SIZE)
    on = resting(BOOK, "book0", (0.6, 0.4), BOOK_SIZE, yaw=0.7, base_z=0.75)
    hovering = resting(BOOK, "book1", (0.4, 0.6), BOOK_SIZE, base_z=0.75 + 0.05)
    beside = resting(BOOK, "book2", (0.5, 1.2), BOOK_SIZE, base_z=0.75)  # centre off the top
    state = state_of(table, on, hovering, beside)
    assert domain.on_top(state, on[0], table[0])
    assert not domain.on_top(state, hovering[0], table[0])
    assert not domain.on_top(state, beside[0], table[0])


def test_on_top_of_a_shelf_holds_on_every_level(domain):
    shelf = resting(SHELF, "shelf", (0.0, 0.0), (0.3, 0.9, 1.05))
    levels = bodies.levels_of(bodies.SHELF, np.array([0.3, 0.9, 1.05]), 0)
    floors = bodies.level_floors(np.array([0.3, 0.9, 1.05]), levels)
    on_second = resting(BOOK, "book0", (0.0, 0.1), BOOK_SIZE, base_z=floors[1] + 1.05 / 2)
    between = resting(BOOK, "book1", (0.0, -0.1), BOOK_SIZE, base_z=floors[1] + 1.05 / 2 + 0.1)
    state = state_of(shelf, on_second, between)
    assert levels == 3
    assert domain.on_top(state, on_second[0], shelf[0])
    assert not domain.on_top(state, between[0], shelf[0])


def test_inside_needs_every_corner_in_the_interior(domain):
    box = resting(STORAGE_BOX, "box", (0.0, 0.0), (0.6, 0.45, 0.22), yaw=0.3, open=1.0)
    bottom = bodies.CONTAINER_WALL
    local_in = geo.from_frame(np.array([0.05, 0.02, 0.0]), np.zeros(3), 0.3)
    inside = resting(BOOK, "book0", local_in[:2], BOOK_SIZE, yaw=0.3, base_z=bottom)
    # Turned across the box, the book's corners cross the side walls.
    across = resting(
        BOOK, "book1", (0.0, 0.0), (0.5, 0.16, 0.04), yaw=0.3 + np.pi / 2, base_z=bottom
    )
    state = state_of(box, inside, across)
    assert domain.inside(state, inside[0], box[0])
    assert not domain.inside(state, across[0], box[0])


def test_under_needs_the_floor_beneath_and_room_above(domain):
    bed_size = np.array([1.9, 1.2, 0.5])
    bed = resting(BED, "bed", (0.0, 0.0), bed_size)
    shoe = resting(SHOE, "shoe0", (0.5, 0.3), (0.28, 0.11, 0.09))
    tall = resting(SHOE, "shoe1", (-0.5, -0.3), (0.28, 0.11, bodies.bed_clearance(bed_size) + 0.05))
    outside = resting(SHOE, "shoe2", (1.3, 0.0), (0.28, 0.11, 0.09))
    # Centre under the frame, toe sticking out: not wholly under it.
    sticking_out = resting(SHOE, "shoe3", (0.9, -0.3), (0.28, 0.11, 0.09))
    state = state_of(bed, shoe, tall, outside, sticking_out)
    assert domain.under(state, shoe[0], bed[0])
    assert not domain.under(state, tall[0], bed[0])
    assert not domain.under(state, outside[0], bed[0])
    assert not domain.under(state, sticking_out[0], bed[0])


def test_next_to_needs_a_small_gap(domain):
    sink = resting(SINK, "sink", (0.0, 0.0), (0.4, 0.4, 0.05), base_z=0.9)
    gap = geo.NEXT_TO_DISTANCE / 2
    beside = resting(BOOK, "book0", (0.2 + gap + 0.08, 0.0), (0.16, 0.16, 0.02), base_z=0.9)
    far = resting(
        BOOK, "book1", (0.2 + 2 * geo.NEXT_TO_DISTANCE + 0.08, 0.0), (0.16, 0.16, 0.02), base_z=0.9
    )
    overlapping = resting(BOOK, "book2", (0.1, 0.1), (0.16, 0.16, 0.02), base_z=0.95)
    state = state_of(sink, beside, far, overlapping)
    assert domain.next_to(state, beside[0], sink[0])
    assert not domain.next_to(state, far[0], sink[0])
    assert not domain.next_to(state, overlapping[0], sink[0])


def test_inside_a_container_is_not_on_top_of_its_support(domain):
    suitcase = resting(SUITCASE, "suitcase", (0.0, 0.0), (0.95, 0.58, 0.24), open=0.0)
    shoe = resting(SHOE, "shoe0", (0.1, 0.0), (0.28, 0.11, 0.12), base_z=bodies.CONTAINER_WALL)
    loose = resting(SHOE, "shoe1", (1.0, 1.0), (0.28, 0.11, 0.12))
    atoms = {str(a) for a in domain.abstract(state_of(suitcase, shoe, loose))}
    # The bottom is as thin as OnTop's tolerance: without the rule the shoe would also be on
    # the floor and GraspFromSurface would take it out of a closed suitcase.
    assert "Inside(shoe0,suitcase)" in atoms and "OnTop(shoe0,floor)" not in atoms
    assert "OnTop(shoe1,floor)" in atoms


def test_abstract_reports_the_relations(domain):
    table = resting(TABLE, "table", (0.5, 0.5), TABLE_SIZE)
    book = resting(BOOK, "book0", (0.6, 0.4), BOOK_SIZE, base_z=0.75)
    state = state_of(table, book)
    atoms = {str(a) for a in domain.abstract(state)}
    assert {"OnTop(book0,table)", "HandEmpty()", "CanNavigate()"} <= atoms
    assert "Reachable(book0)" not in atoms  # the robot starts in a far corner

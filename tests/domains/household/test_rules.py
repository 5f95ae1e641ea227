"""The dead ends of the calibrated families: an early choice that a later step cannot undo.

Each rule has a hand-built case where the early choice makes the later step impossible and
one where it does not.
"""

import numpy as np
import pytest

from tamp_ll.domains.household import bodies
from tamp_ll.domains.household import geometry as geo
from tamp_ll.domains.household.catalog import (
    BASE_X,
    BASE_Y,
    BED,
    BOOK,
    DRESSER,
    EXTENTS,
    FOOD,
    FRIDGE,
    HAND,
    HAND_EMPTY,
    HELD_IDX,
    OPEN_IDX,
    POS,
    QUAT,
    RAG,
    ROBOT,
    SHELF,
    SHOE,
    TABLE,
)
from tamp_ll.domains.household.physics import ROBOT_HEIGHT
from tamp_ll.domains.household.world import CARRY_GAP, OPERATORS, HouseholdDomain

from .helpers import family, resting, robot_at, state_of

OPS = {op.name: op for op in OPERATORS}
GRID_STEP = 0.01  # release offsets tried along a shelf level or under a bed


@pytest.fixture(scope="module")
def domain():
    return HouseholdDomain(settle_steps=240)


def step(domain, state, name, objs, params=()):
    """One controller step by name (None when it fails)."""
    op = OPS[name].ground(tuple(objs))
    return domain.step(state, op, np.asarray(params, dtype=float))


def holding(state, obj, yaw, grip):
    """`state` with `obj` carried over the robot's base at world `yaw`, hand at `grip`."""
    robot = state[ROBOT].copy()
    vec = state[obj].copy()
    vec[POS] = [robot[BASE_X], robot[BASE_Y], ROBOT_HEIGHT + CARRY_GAP + vec[EXTENTS][2] / 2]
    vec[QUAT] = geo.yaw_quat(yaw)
    vec[HELD_IDX] = 1.0
    robot[HAND] = geo.from_frame(np.asarray(grip, dtype=float), vec[POS], yaw)
    robot[HAND_EMPTY] = 0.0
    return state.with_updates({obj: vec, ROBOT: robot})


# ----- polishing_furniture: the rag must be pressed flat to wipe --------------------------
def polishing_scene():
    """A table with the rag, a dusty dresser, the robot beside the table."""
    table = resting(TABLE, "table", (1.0, 0.0), (0.6, 1.0, 0.75))
    rag = resting(RAG, "rag", (0.85, 0.0), (0.16, 0.16, 0.015), base_z=0.75)
    dresser = resting(DRESSER, "dresser", (-1.2, 1.0), (0.5, 1.0, 0.8), dusty=1.0)
    state = state_of(table, rag, dresser, robot=robot_at(0.3, 0.0, 0.0))
    return state, {o.name: o for o in state.objects}


@pytest.mark.parametrize(
    ("grip", "wipes"),
    [((0.0, 0.0, 0.038), True), ((0.11, 0.0, 0.03), False), ((0.0, 0.0, 0.055), False)],
    ids=["pressing", "pinching-the-edge", "from-above"],
)
def test_the_grasp_of_the_rag_decides_a_later_clean(domain, grip, wipes):
    state, objs = polishing_scene()
    held = step(domain, state, "GraspFromSurface", (objs["rag"], objs["table"]), grip)
    assert held is not None, domain.last_failure  # every hold passes the grasp itself
    near = step(domain, held, "NavigateTo", (objs["dresser"],), (0.7, 0.0))
    assert near is not None and domain.reachable(near, objs["dresser"])
    cleaned = step(domain, near, "Clean", (objs["dresser"], objs["rag"]))
    assert (cleaned is not None) == wipes
    if not wipes:
        assert "pressed flat" in domain.last_failure


# ----- re_shelving_library_books: a book mid-level takes a second book's room -------------
SHELF_SIZE = np.array([0.22, 2 * 0.24 + 0.1 + 2 * bodies.BOARD_THICKNESS, 0.44])  # one level
SHELVED_BOOK = (0.24, 0.16, 0.04)
ALONG_SHELF = np.pi / 2  # a book's long side (x) along the shelf's width (y)


def shelving_scene():
    """A one-level shelf sized for two books end to end, the robot facing it, book0 held."""
    shelf = resting(SHELF, "shelf", (0.0, 0.0), SHELF_SIZE)
    books = [resting(BOOK, f"book{i}", (1.5, 1.5 - 0.3 * i), SHELVED_BOOK) for i in range(2)]
    state = state_of(shelf, *books, robot=robot_at(0.65, 0.0, np.pi))
    objs = {o.name: o for o in state.objects}
    return holding(state, objs["book0"], ALONG_SHELF, (0.0, 0.0, 0.03)), objs


def level_offset(along: float) -> np.ndarray:
    """PlaceOnTop params: a book on the level, `along` the shelf from its middle."""
    floor = bodies.level_floors(SHELF_SIZE, 1)[0]
    return np.array([0.02, along, floor + SHELVED_BOOK[2] / 2 + 0.005])


def fits_somewhere(domain, state, book, shelf) -> bool:
    """Some release along the level holds the second book."""
    half = SHELF_SIZE[1] / 2
    for along in np.arange(-half, half + 1e-9, GRID_STEP):
        if step(domain, state, "PlaceOnTop", (book, shelf), level_offset(along)) is not None:
            return True
    return False


@pytest.mark.parametrize(("first_at", "room_left"), [(0.0, False), (-0.165, True)])
def test_a_book_left_mid_level_leaves_no_room_for_the_next(domain, first_at, room_left):
    state, objs = shelving_scene()
    shelf = objs["shelf"]
    placed = step(domain, state, "PlaceOnTop", (objs["book0"], shelf), level_offset(first_at))
    assert placed is not None and domain.on_top(placed, objs["book0"], shelf)
    second = holding(placed, objs["book1"], ALONG_SHELF, (0.0, 0.0, 0.03))
    assert fits_somewhere(domain, second, objs["book1"], shelf) == room_left


# ----- unpacking_suitcase: a shoe goes under the low bed only held low ---------------------
BED_SIZE = np.array([1.9, 1.2, bodies.BED_FRAME_HEIGHT + 0.15])  # 0.15 under the frame
SHOE_SIZE = (0.28, 0.11, 0.12)


def under_bed_offsets():
    """PlaceUnder params over the strip of floor under the bed's +x long side."""
    z = -BED_SIZE[2] / 2 + SHOE_SIZE[2] / 2 + 0.005
    for dx in np.arange(-0.6, 0.6 + 1e-9, 4 * GRID_STEP):
        for dy in np.arange(0.2, 0.55 + 1e-9, 2 * GRID_STEP):
            yield np.array([dx, dy, z])


@pytest.mark.parametrize(
    ("grip", "goes_under"),
    [((0.0, 0.0, 0.1), False), ((0.17, 0.0, 0.0), True)],
    ids=["from-above", "by-the-heel"],
)
def test_a_shoe_grasped_from_above_cannot_go_under_a_low_bed(domain, grip, goes_under):
    bed = resting(BED, "bed", (0.0, 0.0), BED_SIZE)
    shoe = resting(SHOE, "shoe0", (0.0, 1.5), SHOE_SIZE)
    state = state_of(bed, shoe, robot=robot_at(0.6, 1.5, np.pi))
    objs = {o.name: o for o in state.objects}
    held = step(domain, state, "GraspFromSurface", (objs["shoe0"], objs["floor"]), grip)
    assert held is not None, domain.last_failure  # both holds lift it
    beside = step(domain, held, "NavigateTo", (objs["bed"],), (0.0, 1.0))
    assert beside is not None, domain.last_failure
    placed = [
        step(domain, beside, "PlaceUnder", (objs["shoe0"], objs["bed"]), params)
        for params in under_bed_offsets()
    ]
    assert any(p is not None for p in placed) == goes_under


# ----- putting_leftovers_away: the fridge door's shelves need the front of each level -----
FRIDGE_SIZE = np.array([0.5, 0.55, 1.4])
FOOD_SIZE = (0.15, 0.14, 0.12)


@pytest.mark.parametrize(("depth", "closes"), [(0.16, False), (-0.12, True)], ids=["front", "back"])
def test_a_leftover_at_the_front_keeps_the_fridge_door_open(domain, depth, closes):
    fridge = resting(FRIDGE, "fridge", (0.0, 0.0), FRIDGE_SIZE, open=1.0)
    food = resting(FOOD, "food0", (1.5, 1.5), FOOD_SIZE)
    # Clear of the door's swing (a quarter-disc of radius 0.55 about the hinge).
    state = state_of(fridge, food, robot=robot_at(0.85, -0.45, np.pi))
    objs = {o.name: o for o in state.objects}
    held = holding(state, objs["food0"], 0.0, (0.0, 0.0, 0.08))
    floor = bodies.level_floors(FRIDGE_SIZE, 3)[1]
    params = (depth, -0.1, floor + FOOD_SIZE[2] / 2 + 0.005)
    inside = step(domain, held, "PlaceInside", (objs["food0"], objs["fridge"]), params)
    assert inside is not None, domain.last_failure
    assert domain.inside(inside, objs["food0"], objs["fridge"])  # the placement is fine
    closed = step(domain, inside, "Close", (objs["fridge"],))
    assert (closed is not None) == closes


def test_fridges_and_file_cabinets_keep_their_doors_off_the_side_walls():
    for name, cabinet in (
        ("putting_leftovers_away", "fridge"),
        ("organizing_file_cabinet", "cabinet"),
    ):
        domain = family(name)
        for index in range(4):
            task = domain.sample_task(np.random.default_rng([0, 0, index, 0]))
            obj = next(o for o in task.init.objects if o.name == cabinet)
            opened = task.init[obj].copy()
            opened[OPEN_IDX] = 1.0
            assert not domain.simulator.panel_collides(task.init, obj, opened), (name, index)
        domain.close()


def test_a_held_state_is_what_the_world_builds(domain):
    state, objs = polishing_scene()
    held = step(domain, state, "GraspFromSurface", (objs["rag"], objs["table"]), (0, 0, 0.038))
    built = holding(state, objs["rag"], 0.0, (0.0, 0.0, 0.038))
    assert np.allclose(held[objs["rag"]], built[objs["rag"]])
    assert np.allclose(held[ROBOT], built[ROBOT])

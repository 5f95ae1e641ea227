"""At rest (issue 35): hand-built bodies at and near a table's edge, and cases from learned plans.

The rule before (every movable calm for REST_STEPS = 5 steps, 21 ms) accepts a box whose
centre lies 0-2 mm past the edge: it is still for those steps and then tips off. The rule
now also needs the released body's centre of mass SUPPORT_MARGIN inside its support
(`PhysicsWorld.support_margin`), the stored result to stay put when the world restarts
from it (`hold_drift`: HOLD_STEPS, a tilted rest HOLD_TILTED_STEPS), a can's rolling
friction, and a long tumble's result from a world built afresh. A well-supported body is
accepted as before.
"""

import math

import numpy as np
import pytest

from tamp_ll.core.structs import Object, State
from tamp_ll.domains.household import bodies, physics
from tamp_ll.domains.household import geometry as geo
from tamp_ll.domains.household.catalog import (
    BASE_X,
    BASE_Y,
    BIN,
    BOOK,
    CAN,
    CLOTHING,
    COUNTER,
    EXTENTS,
    FLOOR,
    FOLDER,
    FOOD,
    HAND,
    HAND_EMPTY,
    HELD_IDX,
    MUG,
    MUG_MODEL,
    POS,
    QUAT,
    RAG,
    ROBOT,
    SHOE,
    SINK,
    TABLE,
    TEDDY_MODEL,
    TOY,
    TRASH_CAN,
)
from tamp_ll.domains.household.controllers import upright
from tamp_ll.domains.household.physics import ROBOT_HEIGHT, hull_margin
from tamp_ll.domains.household.world import CARRY_GAP, OPERATORS, HouseholdDomain

from .helpers import TEST_SETTLE_STEPS, resting, robot_at, state_of
from .test_probes import BIN_SIZE, CAN_SIZE, holding

OPS = {op.name: op for op in OPERATORS}
TABLE_SIZE = (0.6, 1.0, 0.75)  # at the origin: its +x edge at x = 0.3, its +y edge at 0.5
TOP = TABLE_SIZE[2]
DRIFT_STEPS = 480  # 2 s of free simulation after the settle, as experiment=verify
FELL = 0.05  # m: a body that moved this much in the 2 s fell off
STAYED = 0.001  # m: a body at rest moves less than this in the 2 s
BOOK_SIZE = (0.24, 0.16, 0.04)

# (id, type, extents, how far its box centre lies past the edge (m), layout): layout
# "edge" = past the +x edge, "corner" = past the +x and +y edges, "yaw45" = turned 45
# degrees, past the +x edge. Each is accepted by the old rule and then falls.
NEAR_EDGE = [
    ("book-0mm", BOOK, BOOK_SIZE, 0.0, "edge"),
    ("book-0.5mm", BOOK, BOOK_SIZE, 0.0005, "edge"),
    ("book-1mm", BOOK, BOOK_SIZE, 0.001, "edge"),
    ("book-corner-0mm", BOOK, BOOK_SIZE, 0.0, "corner"),
    ("food-corner-0.5mm", FOOD, (0.14, 0.14, 0.1), 0.0005, "corner"),
    ("clothing-1mm", CLOTHING, (0.3, 0.25, 0.05), 0.001, "edge"),
    ("folder-yaw45-1mm", FOLDER, (0.31, 0.23, 0.015), 0.001, "yaw45"),
    ("shoe-2mm", SHOE, (0.3, 0.12, 0.12), 0.002, "edge"),
]
# Well supported, or near the edge by more than the margin: accepted by both rules.
SUPPORTED = [
    ("book-3mm-inside", BOOK, BOOK_SIZE, -0.003, "edge"),
    ("book-10cm-inside", BOOK, BOOK_SIZE, -0.1, "edge"),
    ("food-corner-5mm-inside", FOOD, (0.14, 0.14, 0.1), -0.005, "corner"),
    ("clothing-yaw45-2cm-inside", CLOTHING, (0.3, 0.25, 0.05), -0.02, "yaw45"),
    ("can-10cm-inside", CAN, (0.066, 0.066, 0.12), -0.1, "edge"),  # 2-3 contact points
    ("mug-10cm-inside", MUG, tuple(MUG_MODEL.extents_at(1.0)), -0.1, "edge"),
    ("teddy-10cm-inside", TOY, tuple(TEDDY_MODEL.extents_at(1.5)), -0.1, "edge"),
]


@pytest.fixture(scope="module")
def domain():
    return HouseholdDomain(settle_steps=TEST_SETTLE_STEPS)


def near_edge_state(type_, extents, past: float, layout: str):
    """The table at the origin and one body on its top, its centre `past` beyond the edge."""
    table = resting(TABLE, "table", (0.0, 0.0), TABLE_SIZE)
    edge_x, edge_y = TABLE_SIZE[0] / 2, TABLE_SIZE[1] / 2
    xy, yaw = (edge_x + past, 0.0), 0.0
    if layout == "corner":
        xy = (edge_x + past, edge_y + past)
    elif layout == "yaw45":
        yaw = math.pi / 4
    item = resting(type_, "item", xy, extents, yaw=yaw, base_z=TOP)
    return state_of(table, item), item[0]


def settle_and_watch(domain, case, supported: bool) -> tuple[bool, bool, float]:
    """(at rest, still on the table, displacement over the next 2 s) of the case's body
    released where it stands, settled by the old rule (no support check) or the new."""
    _, type_, extents, past, layout = case
    state, item = near_edge_state(type_, extents, past, layout)
    world = domain.physics
    world.invalidate()
    world.sync(state)
    body = world.body_of[item]
    at_rest = world.settle(TEST_SETTLE_STEPS, [body], supported=(body,) if supported else ())
    on_table = bool(world.pose(body)[0][2] > TOP)
    drift = world.free_drift([body], DRIFT_STEPS, [body])
    return at_rest, on_table, drift


@pytest.mark.parametrize("case", NEAR_EDGE, ids=[c[0] for c in NEAR_EDGE])
def test_a_body_balanced_on_an_edge_is_not_at_rest(domain, case):
    at_rest, on_table, drift = settle_and_watch(domain, case, supported=False)
    assert at_rest and on_table and drift > FELL, (at_rest, on_table, drift)  # old: falls
    at_rest, on_table, _ = settle_and_watch(domain, case, supported=True)
    assert not (at_rest and on_table)  # new: rejected (still falling, or on the floor)


@pytest.mark.parametrize("case", SUPPORTED, ids=[c[0] for c in SUPPORTED])
def test_a_supported_body_is_at_rest_and_stays(domain, case):
    for supported in (False, True):
        at_rest, on_table, drift = settle_and_watch(domain, case, supported)
        assert at_rest and on_table and drift < STAYED, (supported, at_rest, on_table, drift)


def test_the_support_margin_is_the_distance_to_the_edge(domain):
    # A box's contact points are the corners of its overlap with the top: the margin is
    # the centre's distance to the edge, negative past it.
    for past in (-0.02, -0.005, 0.0005):
        state, item = near_edge_state(BOOK, BOOK_SIZE, past, "edge")
        world = domain.physics
        world.invalidate()
        world.sync(state)
        body = world.body_of[item]
        for _ in range(physics.REST_STEPS):
            physics.p.stepSimulation(physicsClientId=world.client)
        assert world.support_margin(body) == pytest.approx(-past, abs=2e-4)
        world.invalidate()


def test_hull_margin():
    square = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0), (0.5, 0.5)]
    assert hull_margin(square, (0.5, 0.5)) == pytest.approx(0.5)
    assert hull_margin(square, (0.9, 0.5)) == pytest.approx(0.1)
    assert hull_margin(square, (1.2, 0.5)) == pytest.approx(-0.2)
    assert hull_margin([(0.0, 0.0), (1.0, 0.0), (2.0, 0.0)], (1.0, 0.0)) == -math.inf
    assert hull_margin([(0.0, 0.0)], (0.0, 0.0)) == -math.inf


# ----- through `step`: PlaceOnTop near the edge ---------------------------------------------
def holding_book(inside: float):
    """A robot beside the table's +x edge holding a book, and PlaceOnTop params releasing
    it 2 mm over the top with its centre `inside` short of the edge (OnTop's centre test
    passes)."""
    table = resting(TABLE, "table", (0.0, 0.0), TABLE_SIZE)
    book = resting(BOOK, "book", (-1.5, 1.5), BOOK_SIZE)
    state = state_of(table, book, robot=robot_at(TABLE_SIZE[0] / 2 + 0.45, 0.0, math.pi))
    objs = {o.name: o for o in state.objects}
    robot = state[ROBOT].copy()
    vec = state[objs["book"]].copy()
    vec[POS] = [robot[BASE_X], robot[BASE_Y], ROBOT_HEIGHT + CARRY_GAP + BOOK_SIZE[2] / 2]
    vec[QUAT] = geo.yaw_quat(0.0)
    vec[HELD_IDX] = 1.0
    grip = np.array([0.0, 0.0, BOOK_SIZE[2] / 2 + 0.031])
    robot[HAND] = geo.from_frame(grip, vec[POS], 0.0)
    robot[HAND_EMPTY] = 0.0
    held = state.with_updates({objs["book"]: vec, ROBOT: robot})
    params = np.array([TABLE_SIZE[0] / 2 - inside, 0.0, TOP / 2 + vec[EXTENTS][2] / 2 + 0.002])
    return held, (objs["book"], objs["table"]), params


def place_on_top(domain, inside: float):
    held, objs, params = holding_book(inside)
    return domain.step(held, OPS["PlaceOnTop"].ground(objs), params)


def test_place_on_top_within_the_margin_of_the_edge_is_refused(domain, monkeypatch):
    with monkeypatch.context() as old:
        old.setattr(physics, "SUPPORT_MARGIN", -math.inf)  # the rule before issue 35
        assert place_on_top(domain, 0.0005) is not None, domain.last_failure
    assert place_on_top(domain, 0.0005) is None
    assert domain.last_failure == "place: not at rest"


def test_place_on_top_clear_of_the_edge_is_accepted(domain):
    placed = place_on_top(domain, 0.02)
    assert placed is not None, domain.last_failure


# ----- the stored result is at rest when the world restarts from it --------------------------
# From a learned plan of polishing_furniture (issue 35): the rag released next to the sink
# came to rest tilted on the sink's edge, held there by the contacts its settle built up.
# Restarted from its stored pose (every later step and experiment=verify do), it slides
# 23 mm down onto the counter.
LEANING_RAG = {
    "floor": (FLOOR, [0.0, 0.0, -0.025, 0.0, 0.0, 0.0, 1.0, 3.7726163, 4.4760963, 0.05, 0.0]),
    "counter": (
        COUNTER,
        [1.5713958, 0.2161176, 0.4392643, 0.0, 0.0, 1.0, 0.0]
        + [0.6098248, 2.5588723, 0.8785285, 0.0],
    ),
    "sink": (
        SINK,
        [1.6588311, -0.446976, 0.9010088, 0.0, 0.0, -1.0, 0.0]
        + [0.3220599, 0.3987128, 0.0449607, 0.0],
    ),
    "rag": (
        RAG,
        [1.3914985, -0.2791322, 0.906578, 0.1400223, 0.0366599, -0.958043, 0.2473932]
        + [0.1572286, 0.1581618, 0.011779, 0.0],
    ),
}
RAG_ROBOT = [0.7550317, 0.4663189, -0.2973933, 0.7550317, 0.4663189, 1.04, 1.0]


def rag_state(flat: bool) -> State:
    data = {Object(name, type_): np.array(vec) for name, (type_, vec) in LEANING_RAG.items()}
    data[ROBOT] = np.array(RAG_ROBOT)
    state = State(data)
    if flat:  # the same rag lying on the counter beside the sink
        rag = next(o for o in state.objects if o.name == "rag")
        vec = state[rag].copy()
        vec[QUAT] = geo.yaw_quat(0.0)
        vec[POS] = [1.42, -0.05, 0.8785285 + vec[EXTENTS][2] / 2]
        state = state.with_updates({rag: vec})
    return state


def test_a_rest_that_needs_its_contact_history_is_refused(domain):
    leaning, flat = rag_state(flat=False), rag_state(flat=True)
    assert domain.free_drift(leaning, 2.0) > 0.01  # what experiment=verify measured
    assert domain.simulator.hold_drift(leaning) > physics.HOLD_TOL  # refused by Place
    assert domain.simulator.hold_drift(flat) < physics.HOLD_TOL
    assert domain.free_drift(flat, 2.0) < STAYED


def test_a_can_lying_on_its_side_stays_put(monkeypatch):
    # Without rolling friction a lying can rolls off in pybullet (22 mm in 2 s on a flat
    # floor); the hold check is too short to see it.
    can = resting(CAN, "can0", (0.5, 0.5), (0.066, 0.066, 0.12))
    vec = can[1].copy()
    vec[QUAT] = physics.p.getQuaternionFromEuler([math.pi / 2, 0.0, 0.3])
    vec[POS][2] = 0.033
    state = state_of((can[0], vec))
    assert HouseholdDomain(settle_steps=TEST_SETTLE_STEPS).free_drift(state, 2.0) < STAYED
    monkeypatch.setattr(physics, "ROLLING_FRICTION", 0.0)  # before issue 35
    assert HouseholdDomain(settle_steps=TEST_SETTLE_STEPS).free_drift(state, 2.0) > 0.01


# ----- a long tumble settles the same whatever ran before --------------------------------------
def test_a_long_tumble_settles_the_same_whatever_ran_before(domain):
    # A can released 15 cm over a bin's floor, beside another, tumbles for longer than
    # FRESH_AFTER steps; after other simulations the same release ended 4e-6 m elsewhere
    # (restoreState leaves solver state behind; longer tumbles end centimetres apart or
    # with other atoms). Its result now comes from a world built afresh: exactly the same.
    bin_ = resting(BIN, "bin", (1.0, 0.0), BIN_SIZE, open=1.0)
    can = resting(CAN, "can0", (-1.5, 1.5), CAN_SIZE)
    other = resting(CAN, "can1", (1.05, 0.08), CAN_SIZE, base_z=bodies.CONTAINER_WALL)
    state = state_of(bin_, can, other, robot=robot_at(0.45, 0.0, 0.0))
    objs = {o.name: o for o in state.objects}
    held = holding(state, objs["can0"], 0.0, (0.0, 0.0, CAN_SIZE[2] / 2 + 0.031))
    op = OPS["PlaceInside"].ground((objs["can0"], objs["bin"]))
    floor = -BIN_SIZE[2] / 2 + bodies.CONTAINER_WALL + CAN_SIZE[2] / 2
    params = np.array([0.02, -0.03, floor + 0.15])
    first = domain.step(held, op, params)
    assert domain.physics.settled_steps > physics.FRESH_AFTER
    for dz in (0.05, 0.1, 0.2):  # other simulations in between
        domain.step(held, op, params + np.array([0.0, 0.0, dz]))
    again = domain.step(State({o: v.copy() for o, v in held.data.items()}), op, params)
    assert (first is None) == (again is None)
    if first is not None:
        for obj in first.objects:
            assert np.array_equal(first[obj], again[obj]), obj.name


# ----- a tilted rest is held for 2 s -------------------------------------------------------------
# From a learned plan of throwing_away_leftovers (issue 35): the last food box came to rest
# tilted 0.3 rad on the two before it in the trash can. Restarted from its stored pose it
# stays still for about a second (0.2 mm after HOLD_STEPS) and then topples, 100 mm.
TILTED_FOOD = {
    "floor": (FLOOR, [0.0, 0.0, -0.025, 0.0, 0.0, 0.0, 1.0, 3.8367615, 3.8845024, 0.05, 0.0]),
    "trash_can": (
        TRASH_CAN,
        [-1.0048839, 0.9549073, 0.2833592, 0.0, 0.0, 0.0279918, 0.9996082]
        + [0.435096, 0.3813364, 0.5667183, 1.0],
    ),
    "food0": (
        FOOD,
        [-0.9998239, 0.9793356, 0.0426976, 8.6e-06, 1.12e-05, 0.2473475, 0.9689268]
        + [0.1517481, 0.1191031, 0.0557284, 0.0],
    ),
    "food1": (
        FOOD,
        [-1.0367799, 1.0075586, 0.109514, -0.0004354, -0.0015914, -0.6708108, 0.7416267]
        + [0.1138175, 0.123584, 0.0778632, 0.0],
    ),
    "food2": (
        FOOD,
        [-1.1170168, 0.9630181, 0.175037, 0.0703879, -0.265737, -0.1536134, 0.9491218]
        + [0.1349798, 0.1264462, 0.0690403, 0.0],
    ),
}
FOOD_ROBOT = [-0.6782647, 0.2328435, 1.9955954, -0.6782647, 0.2328435, 1.04, 1.0]


def test_a_tilted_rest_is_held_for_two_seconds(domain):
    data = {Object(name, type_): np.array(vec) for name, (type_, vec) in TILTED_FOOD.items()}
    data[ROBOT] = np.array(FOOD_ROBOT)
    state = State(data)
    food2 = next(o for o in state.objects if o.name == "food2")
    assert not upright(state[food2][QUAT])
    assert domain.simulator.hold_drift(state, physics.HOLD_STEPS) < physics.HOLD_TOL
    assert domain.simulator.hold_drift(state, physics.HOLD_TILTED_STEPS) > FELL

"""Probes of physically impossible outcomes (issue 18): each must be rejected or at rest.

Every probe calls only the domain's own `step`, as a researcher poking at the controllers
would; `probe_*` return what was accepted, so the same probes measure the old physics.
"""

import math

import numpy as np
import pytest

from tamp_ll.core.structs import State
from tamp_ll.domains.household import bodies
from tamp_ll.domains.household import geometry as geo
from tamp_ll.domains.household.catalog import (
    BASE_X,
    BASE_Y,
    BIN,
    CAN,
    EXTENTS,
    FOOD,
    FRIDGE,
    HAND,
    HAND_EMPTY,
    HELD_IDX,
    POS,
    QUAT,
    ROBOT,
    TABLE,
)
from tamp_ll.domains.household.physics import ROBOT_HEIGHT, ROBOT_RADIUS
from tamp_ll.domains.household.world import CARRY_GAP, OPERATORS, HouseholdDomain

from .helpers import resting, robot_at, state_of

OPS = {op.name: op for op in OPERATORS}
REST_TOL = 0.002  # goal of issue 18: stored heights within 2 mm of rest
CAN_SIZE = (0.066, 0.066, 0.12)
BIN_SIZE = (0.34, 0.34, 0.5)
FRIDGE_SIZE = np.array([0.5, 0.55, 1.4])  # depth, width, height: three levels
FOOD_SIZE = (0.14, 0.14, 0.1)


@pytest.fixture(scope="module")
def domain():
    return HouseholdDomain(settle_steps=240)


def step(domain, state, name, objs, params=()):
    """One controller step by name (None when it fails)."""
    return domain.step(state, OPS[name].ground(tuple(objs)), np.asarray(params, dtype=float))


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


# ----- a release in mid-air is stored at rest ---------------------------------------------
DROP_HEIGHTS = (0.10, 0.15, 0.20)  # above the can's rest height on the bin's floor


def probe_mid_air(domain) -> list[float | None]:
    """Stored height above rest of a can released DROP_HEIGHTS above a bin's floor (None:
    the step failed)."""
    bin_ = resting(BIN, "bin", (1.0, 0.0), BIN_SIZE, open=1.0)
    can = resting(CAN, "can0", (-1.5, 1.5), CAN_SIZE)
    state = state_of(bin_, can, robot=robot_at(0.45, 0.0, 0.0))
    objs = {o.name: o for o in state.objects}
    held = holding(state, objs["can0"], 0.0, (0.0, 0.0, CAN_SIZE[2] / 2 + 0.031))
    rest = -BIN_SIZE[2] / 2 + bodies.CONTAINER_WALL + CAN_SIZE[2] / 2  # bin frame
    heights: list[float | None] = []
    for drop in DROP_HEIGHTS:
        placed = step(domain, held, "PlaceInside", (objs["can0"], objs["bin"]), (0, 0, rest + drop))
        if placed is None:
            heights.append(None)
            continue
        stored = float(placed[objs["can0"]][POS][2] - held[objs["bin"]][POS][2])
        heights.append(stored - rest)
    return heights


def test_a_release_in_mid_air_is_stored_at_rest(domain):
    heights = probe_mid_air(domain)
    # Dropped 10 and 20 cm the can lands upright; dropped 15 cm it tips over and lies on
    # its side (with a can's rolling friction, issue 35; before, it rolled against the wall
    # and was rejected, not Inside). Whatever is accepted is stored where it came to rest.
    lying = CAN_SIZE[0] / 2 - CAN_SIZE[2] / 2  # its centre on its side, from upright
    assert len([h for h in heights if h is not None]) == 3, domain.last_failure
    assert abs(heights[0]) <= REST_TOL and abs(heights[2]) <= REST_TOL, heights
    assert abs(heights[1] - lying) <= REST_TOL, heights


# ----- the hand cannot pass through a fridge's side ---------------------------------------
def fridge_scene(open_: float):
    """A fridge at the origin facing +x, a food item far away."""
    fridge = resting(FRIDGE, "fridge", (0.0, 0.0), FRIDGE_SIZE, open=open_)
    food = resting(FOOD, "food0", (-1.5, 1.5), FOOD_SIZE)
    return fridge, food


def level_params() -> list[np.ndarray]:
    """PlaceInside params: three spots on each of the fridge's levels."""
    levels = bodies.level_floors(FRIDGE_SIZE, 3)
    return [
        np.array([dx, dy, z + FOOD_SIZE[2] / 2 + 0.005])
        for z in levels
        for dx in (-0.1, 0.0, 0.1)
        for dy in (-0.1, 0.1)
    ]


def probe_fridge(domain, base_xy, yaw) -> tuple[int, int]:
    """(accepted, tried) PlaceInside of a held item into the open fridge's levels."""
    state = state_of(*fridge_scene(1.0), robot=robot_at(*base_xy, yaw))
    objs = {o.name: o for o in state.objects}
    held = holding(state, objs["food0"], yaw, (0.0, 0.0, FOOD_SIZE[2] / 2 + 0.031))
    tries = level_params()
    accepted = sum(
        step(domain, held, "PlaceInside", (objs["food0"], objs["fridge"]), params) is not None
        for params in tries
    )
    return accepted, len(tries)


# Beside the fridge's -y side (the door opens on +y), wholly behind its front face.
BESIDE_FRIDGE = [
    ((x, -(FRIDGE_SIZE[1] / 2 + ROBOT_RADIUS + 0.03)), math.pi / 2)
    for x in (-0.1, FRIDGE_SIZE[0] / 2 - ROBOT_RADIUS)
]


@pytest.mark.parametrize(("base_xy", "yaw"), BESIDE_FRIDGE, ids=["mid-side", "front-edge"])
def test_place_inside_from_beside_the_fridge_is_rejected(domain, base_xy, yaw):
    accepted, _ = probe_fridge(domain, base_xy, yaw)
    assert accepted == 0


def test_place_inside_from_in_front_of_the_fridge_is_accepted(domain):
    accepted, _ = probe_fridge(domain, (FRIDGE_SIZE[0] / 2 + 0.45, 0.0), math.pi)
    assert accepted >= 6  # most spots of the lower two levels


# ----- the robot may not stand where the door swings ----------------------------------------
def door_swing_bases() -> list[tuple[float, float]]:
    """Base centres inside the door's swept quarter-disc, clear of both of its end poses."""
    hinge = np.array([FRIDGE_SIZE[0] / 2, FRIDGE_SIZE[1] / 2])
    bases = []
    for x in np.arange(0.53, 0.7, 0.04):
        for y in np.arange(0.0, -0.2, -0.04):
            inside_swing = np.hypot(x - hinge[0], y - hinge[1]) < FRIDGE_SIZE[1]
            clear_of_closed = x - ROBOT_RADIUS > hinge[0] + 0.025  # the door and its bins
            clear_of_open = y + ROBOT_RADIUS < hinge[1]
            if inside_swing and clear_of_closed and clear_of_open:
                bases.append((float(x), float(y)))
    return bases


def probe_door_swing(domain, bases) -> int:
    """How many Open(fridge) succeed with the base at each of `bases`, facing the fridge."""
    accepted = 0
    for x, y in bases:
        state = state_of(*fridge_scene(0.0), robot=robot_at(x, y, math.atan2(-y, -x)))
        fridge = next(o for o in state.objects if o.name == "fridge")
        assert domain.reachable(state, fridge)
        accepted += step(domain, state, "Open", (fridge,)) is not None
    return accepted


def test_open_with_the_base_in_the_door_swing_is_rejected(domain):
    bases = door_swing_bases()
    assert len(bases) >= 5
    assert probe_door_swing(domain, bases) == 0


def test_open_with_the_base_clear_of_the_swing_is_accepted(domain):
    assert probe_door_swing(domain, [(FRIDGE_SIZE[0] / 2 + 0.6, -0.45)]) == 1


# ----- the hand may not start inside the object it grasps ---------------------------------
# Hand centres wholly inside the food box (half extents 0.07, 0.07, 0.05; hand radius 0.03).
INSIDE_GRIPS = [(0.0, 0.0, 0.0), (0.03, 0.02, 0.0), (-0.03, 0.0, 0.015)]


def probe_grasp_inside(domain, grips) -> int:
    """How many grasps of a food box on a table succeed with the hand at each offset."""
    table = resting(TABLE, "table", (1.0, 0.0), (0.6, 1.0, 0.75))
    food = resting(FOOD, "food0", (0.85, 0.0), FOOD_SIZE, yaw=0.2, base_z=0.75)
    state = state_of(table, food, robot=robot_at(0.2, 0.0, 0.0))
    objs = {o.name: o for o in state.objects}
    return sum(
        step(domain, state, "GraspFromSurface", (objs["food0"], objs["table"]), grip) is not None
        for grip in grips
    )


def test_a_grasp_with_the_hand_inside_the_object_is_rejected(domain):
    assert probe_grasp_inside(domain, INSIDE_GRIPS) == 0
    assert "inside" in domain.last_failure


def test_a_grasp_with_the_hand_on_the_object_is_accepted(domain):
    on_top = FOOD_SIZE[2] / 2 + 0.031
    assert probe_grasp_inside(domain, [(0.0, 0.0, on_top), (0.03, -0.02, on_top)]) == 2


# ----- determinism: a step is a function of (state, op, params) -----------------------------
def test_a_step_is_the_same_after_any_other_simulation(domain):
    state = state_of(*fridge_scene(1.0), robot=robot_at(FRIDGE_SIZE[0] / 2 + 0.45, 0.0, math.pi))
    objs = {o.name: o for o in state.objects}
    held = holding(state, objs["food0"], math.pi, (0.0, 0.0, FOOD_SIZE[2] / 2 + 0.031))
    params = level_params()[1]
    first = step(domain, held, "PlaceInside", (objs["food0"], objs["fridge"]), params)
    assert first is not None, domain.last_failure
    # Other scenes and controllers in between: drops, grasps, door swings, other spots.
    probe_mid_air(domain)
    probe_grasp_inside(domain, INSIDE_GRIPS[:1])
    probe_door_swing(domain, door_swing_bases()[:2])
    for other in level_params()[2:5]:
        step(domain, held, "PlaceInside", (objs["food0"], objs["fridge"]), other)
    fresh = State({o: v.copy() for o, v in held.data.items()})  # no cached scene or atoms
    again = step(domain, fresh, "PlaceInside", (objs["food0"], objs["fridge"]), params)
    assert again is not None
    for obj in first.objects:
        assert np.array_equal(first[obj], again[obj]), obj.name

"""Shared builders of the household tests: families from their configs, hand-built states."""

from __future__ import annotations

import numpy as np

from tamp_ll.config.loading import load_domain
from tamp_ll.core.structs import Object, State
from tamp_ll.domains.household import bodies
from tamp_ll.domains.household.catalog import FLOOR, ROBOT
from tamp_ll.domains.household.scene import flags_for
from tamp_ll.domains.household.world import HouseholdDomain, entity_vector, hand_home

TEST_SETTLE_STEPS = 240  # the configs' cap of the settle to rest
ROOM = 4.0


def family(name: str) -> HouseholdDomain:
    """A family from its config file, settling fewer steps."""
    return load_domain(f"household/{name}", settle_steps=TEST_SETTLE_STEPS)


def floor_entry() -> tuple[Object, np.ndarray]:
    """A 4 x 4 room centred on the origin."""
    floor = Object("floor", FLOOR)
    vec = entity_vector(
        [0.0, 0.0, -bodies.FLOOR_THICKNESS / 2], 0.0, [ROOM, ROOM, bodies.FLOOR_THICKNESS],
        flags_for(FLOOR),
    )  # fmt: skip
    return floor, vec


def robot_at(x: float, y: float, yaw: float = 0.0) -> np.ndarray:
    """An empty-handed robot."""
    return np.concatenate([[x, y, yaw], hand_home(x, y), [1.0]])


def resting(
    type_, name: str, xy, extents, yaw: float = 0.0, base_z: float = 0.0, **flags
) -> tuple[Object, np.ndarray]:
    """A body whose bottom is at `base_z`."""
    extents = np.asarray(extents, dtype=float)
    center = [float(xy[0]), float(xy[1]), base_z + float(extents[2]) / 2]
    return Object(name, type_), entity_vector(center, yaw, extents, flags_for(type_, **flags))


def state_of(*entries: tuple[Object, np.ndarray], robot: np.ndarray | None = None) -> State:
    """A state of the entries plus the floor and a robot far from everything."""
    data = dict([floor_entry(), *entries])
    data[ROBOT] = robot_at(-1.6, -1.6) if robot is None else robot
    return State(data)

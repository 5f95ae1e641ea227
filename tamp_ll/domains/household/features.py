"""The household sampler features and aux signals (the `operator` feature group).

A sampler of a household controller sees the robot (7), the carried object's geometry (10)
and each of the operator's objects' geometry (10 each), named by the object's role in the
controller, so that generic models pool operators by controller. Aux signals are the
intended targets of params, computed analytically (docs/household.md, "Features and aux
signals").
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tamp_ll.core.structs import GroundOperator, Object, State
from tamp_ll.domains.household import geometry as geo
from tamp_ll.domains.household.catalog import (
    GEOMETRY_DIM,
    GEOMETRY_FEATURES,
    HELD_IDX,
    POS,
    ROBOT,
    ROBOT_FEATURES,
)
from tamp_ll.domains.household.kinematics import (
    grasp_point,
    held_object,
    nav_base,
    release_pose,
    shoulder,
    upright_box,
    yaw_of,
)
from tamp_ll.domains.household.symbolic import (
    CLEAN,
    CLOSE,
    GRASP,
    LOCK,
    NAVIGATE,
    OPEN,
    PLACE_CONTROLLERS,
    PLACE_INSIDE,
    PLACE_NEXT_TO,
    PLACE_ON_TOP,
    PLACE_UNDER,
)

# Feature roles of each controller's objects: generic models pool operators by controller,
# so the names must not depend on the operator (GraspFromSurface vs GraspFromContainer).
ROLES = {
    NAVIGATE.name: ("target",),
    GRASP.name: ("object", "support"),
    PLACE_ON_TOP.name: ("object", "target"),
    PLACE_INSIDE.name: ("object", "target"),
    PLACE_UNDER.name: ("object", "target"),
    PLACE_NEXT_TO.name: ("object", "target", "surface"),
    OPEN.name: ("target",),
    CLOSE.name: ("target",),
    LOCK.name: ("target",),
    CLEAN.name: ("target", "tool"),
}


def payload(state: State) -> np.ndarray:
    """The carried object's geometry (10), zeros when the hand is empty."""
    held = held_object(state)
    return np.zeros(GEOMETRY_DIM) if held is None else state[held][:GEOMETRY_DIM].copy()


def features(state: State, objects: Sequence[Object]) -> np.ndarray:
    """Robot (7), payload (10), then each operator object's geometry (10 each)."""
    parts = [state[ROBOT], payload(state)]
    parts += [state[o][:GEOMETRY_DIM] for o in objects]
    return np.concatenate(parts)


def feature_names(ground_op: GroundOperator) -> tuple[str, ...]:
    """`robot.*`, `payload.*`, then `<role>.*` for the controller's object roles."""
    roles = ROLES[ground_op.controller.name]
    names = [f"robot.{n}" for n in ROBOT_FEATURES]
    names += [f"payload.{n}" for n in GEOMETRY_FEATURES]
    names += [f"{role}.{n}" for role in roles for n in GEOMETRY_FEATURES]
    return tuple(names)


def aux_signals(state: State, ground_op: GroundOperator, params: np.ndarray) -> np.ndarray:
    """Intended targets: world frame and the target object's frame (no simulation)."""
    params = ground_op.controller.clip(params)
    name = ground_op.controller.name
    objs = ground_op.objects
    if name == NAVIGATE.name:
        vec = state[objs[0]]
        x, y, yaw = nav_base(state, objs[0], params)
        local = geo.to_frame(np.array([x, y, 0.0]), vec[POS], yaw_of(vec))[:2]
        distance = geo.footprint_distance(np.array([x, y]), upright_box(vec))
        relative = geo.wrap_angle(yaw - yaw_of(vec))
        return np.array([x, y, yaw, local[0], local[1], relative, distance])
    if name == GRASP.name:
        vec = state[objs[0]]
        hand = grasp_point(state, objs[0], params)
        local = geo.to_frame(hand, vec[POS], yaw_of(vec))
        gap = geo.point_box_distance(hand, upright_box(vec))
        reach = float(np.linalg.norm(hand - shoulder(state[ROBOT])))
        return np.concatenate([hand, local, [gap, reach]])
    if name in PLACE_CONTROLLERS:
        obj, target = objs[0], objs[1]
        if state[obj][HELD_IDX] < 0.5:
            return np.zeros(11)
        center, yaw, hand = release_pose(state, obj, target, params)
        tvec = state[target]
        local = geo.to_frame(center, tvec[POS], yaw_of(tvec))
        relative = geo.wrap_angle(yaw - yaw_of(tvec))
        reach = float(np.linalg.norm(hand - shoulder(state[ROBOT])))
        return np.concatenate([center, local, [yaw, relative], hand[:2], [reach]])
    return np.empty(0)

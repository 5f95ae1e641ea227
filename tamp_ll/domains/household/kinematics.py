"""Where things are in a household state, and where controller params put the robot.

Pure functions of a state (no simulation): entity boxes and frames, the arm's shoulder and
reach, and the poses NavigateTo / Grasp / Place* params mean. The symbolic model, the
controllers, the features and the hand-crafted samplers all read them (docs/household.md,
"Controllers").
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from tamp_ll.core.structs import Object, State
from tamp_ll.domains.household import bodies
from tamp_ll.domains.household import geometry as geo
from tamp_ll.domains.household.catalog import (
    BASE_X,
    BASE_YAW,
    EXTENTS,
    FLOOR,
    HAND,
    HELD_IDX,
    LOCKABLE,
    MOVABLE,
    POS,
    QUAT,
    ROBOT,
    spec_of,
)
from tamp_ll.domains.household.physics import HAND_RADIUS, ROBOT_HEIGHT, ROBOT_RADIUS

SHOULDER_HEIGHT = 0.7  # the arm reaches ARM_REACH around this point above the base centre
ARM_REACH = 1.1
# Reachable(o): o's box (a lockable's handle or latch) this close to the shoulder; less than
# ARM_REACH, so that some hand positions on or in o are within reach.
REACHABLE_DISTANCE = 0.85
CARRY_GAP = 0.05  # a carried object rides this far above the robot's top
HAND_HOME_HEIGHT = ROBOT_HEIGHT + HAND_RADIUS + 0.01  # empty hand, above the base centre


def yaw_of(vec: np.ndarray) -> float:
    """Yaw of an entity feature vector."""
    return geo.quat_yaw(vec[QUAT])


def box_of(vec: np.ndarray) -> geo.Box:
    """The oriented box of an entity feature vector."""
    return geo.Box(vec[POS].copy(), yaw_of(vec), vec[EXTENTS].copy(), tuple(vec[QUAT]))


def upright_box(vec: np.ndarray) -> geo.Box:
    """The box of an entity, ignoring any tilt (furniture, containers and lockables)."""
    return geo.Box(vec[POS].copy(), yaw_of(vec), vec[EXTENTS].copy())


def entity_vector(
    position: Sequence[float], yaw: float, extents: Sequence[float], flags: Sequence[float] = ()
) -> np.ndarray:
    """Feature vector of an upright entity."""
    return np.concatenate(
        [np.asarray(position, float), geo.yaw_quat(yaw), np.asarray(extents, float), flags]
    )


def shoulder(robot: np.ndarray) -> np.ndarray:
    """The arm's base point."""
    return np.array([robot[BASE_X], robot[BASE_X + 1], SHOULDER_HEIGHT])


def hand_home(x: float, y: float) -> np.ndarray:
    """Empty-hand position over a base at (x, y)."""
    return np.array([x, y, HAND_HOME_HEIGHT])


def lock_point_world(obj: Object, vec: np.ndarray) -> np.ndarray | None:
    """World position of a door's handle or a window's latch (None for other bodies)."""
    floor_z = -float(vec[POS][2])  # the floor is z = 0
    local = bodies.lock_point(spec_of(obj).kind, vec[EXTENTS], floor_z)
    if local is None:
        return None
    return geo.from_frame(local, vec[POS], yaw_of(vec))


def reach_distance(robot: np.ndarray, obj: Object, vec: np.ndarray) -> float:
    """Distance from the shoulder to what Reachable(obj) measures (handle, latch, or box)."""
    point = lock_point_world(obj, vec) if obj.type.is_subtype_of(LOCKABLE) else None
    if point is not None:
        return float(np.linalg.norm(point - shoulder(robot)))
    return geo.point_box_distance(shoulder(robot), upright_box(vec))


def in_reach(robot: np.ndarray, point: np.ndarray) -> bool:
    """The hand can get to `point` from the robot's base."""
    return float(np.linalg.norm(np.asarray(point) - shoulder(robot))) <= ARM_REACH


def floor_of(state: State) -> Object:
    """The room's floor object."""
    return next(o for o in state.objects if o.type == FLOOR)


def base_in_room(state: State, x: float, y: float) -> bool:
    """The base disc lies inside the room's walls."""
    floor = state[floor_of(state)]
    local = geo.to_frame(np.array([x, y, 0.0]), floor[POS], yaw_of(floor))
    half = floor[EXTENTS][:2] / 2 - ROBOT_RADIUS
    return bool(np.all(np.abs(local[:2]) <= half))


def held_object(state: State) -> Object | None:
    """The carried object, if any."""
    for obj in state.objects_of_type(MOVABLE):
        if state[obj][HELD_IDX] > 0.5:
            return obj
    return None


def local_corners(state: State, obj: Object, target: Object) -> np.ndarray:
    """Corners of `obj` in the frame of `target`."""
    tvec = state[target]
    return geo.to_frame(geo.corners(box_of(state[obj])), tvec[POS], yaw_of(tvec))


# NavigateTo's params under `features=scene`: the base's distance from the target's centre
# and its bearing from the target's +x axis (its yaw), so "stand in front of it" is one
# value whatever the target's yaw. Under `operator` they are the world offset (dx, dy).
# Either way the base faces the target's centre (docs/household.md, "Scene features").
TARGET_FRAME_NAV_PARAMS = ("distance", "bearing")


def target_frame_nav(param_names: Sequence[str]) -> bool:
    """NavigateTo params named so are (distance, bearing) in the target's frame."""
    return tuple(param_names) == TARGET_FRAME_NAV_PARAMS


def nav_offset_from_target_frame(state: State, obj: Object, params: np.ndarray) -> np.ndarray:
    """World offset (dx, dy) of target-frame NavigateTo params (distance, bearing)."""
    distance, bearing = float(params[0]), float(params[1])
    angle = yaw_of(state[obj]) + bearing
    return np.array([distance * math.cos(angle), distance * math.sin(angle)])


def nav_target_frame_from_offset(state: State, obj: Object, offset: np.ndarray) -> np.ndarray:
    """Target-frame NavigateTo params (distance, bearing) of a world offset (dx, dy)."""
    dx, dy = float(offset[0]), float(offset[1])
    bearing = geo.wrap_angle(math.atan2(dy, dx) - yaw_of(state[obj]))
    return np.array([math.hypot(dx, dy), bearing])


def nav_base(
    state: State, obj: Object, params: np.ndarray, target_frame: bool = False
) -> tuple[float, float, float]:
    """Base pose (x, y, yaw) of NavigateTo(obj): offset from obj, facing it.

    `params` are the world offset (dx, dy), or (distance, bearing) with `target_frame`.
    """
    center = state[obj][POS]
    if target_frame:
        params = nav_offset_from_target_frame(state, obj, params)
    dx, dy = float(params[0]), float(params[1])
    return float(center[0] + dx), float(center[1] + dy), math.atan2(-dy, -dx)


def carried_pose(
    state: State, obj: Object, x: float, y: float, yaw: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(position, quaternion, hand) of a held object over a base at (x, y, yaw).

    The object keeps its yaw relative to the base and its offset to the hand.
    """
    vec, robot = state[obj], state[ROBOT]
    old_yaw = yaw_of(vec)
    new_yaw = geo.wrap_angle(old_yaw - float(robot[BASE_YAW]) + yaw)
    position = np.array([x, y, ROBOT_HEIGHT + CARRY_GAP + float(vec[EXTENTS][2]) / 2])
    grip = geo.to_frame(robot[HAND], vec[POS], old_yaw)
    hand = geo.from_frame(grip, position, new_yaw)
    return position, geo.yaw_quat(new_yaw), hand


def grasp_point(state: State, obj: Object, params: np.ndarray) -> np.ndarray:
    """World hand position of Grasp(obj) params (offset in the object's yaw frame)."""
    vec = state[obj]
    return geo.from_frame(np.asarray(params[:3], float), vec[POS], yaw_of(vec))


def release_pose(
    state: State, obj: Object, target: Object, params: np.ndarray
) -> tuple[np.ndarray, float, np.ndarray]:
    """(object centre, object yaw, hand) where Place* params release a held object."""
    tvec, vec, robot = state[target], state[obj], state[ROBOT]
    center = geo.from_frame(np.asarray(params[:3], float), tvec[POS], yaw_of(tvec))
    yaw = yaw_of(vec)
    grip = geo.to_frame(robot[HAND], vec[POS], yaw)
    return center, yaw, geo.from_frame(grip, center, yaw)

"""The planar controllers: NavigateTo, Pick and Place as teleports checked by the collision
world (collision.py); a domain's rules enter through its `contains`, `pick_allowed`,
`nav_target`, `place_pose` and `held_object`."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from tamp_ll.core.structs import GroundOperator, Object, State
from tamp_ll.domains.planar import geometry as geo
from tamp_ll.domains.planar.collision import CollisionWorld
from tamp_ll.domains.planar.types import (
    EXTENSION_IDX,
    HAND_EMPTY_IDX,
    HELD,
    MOVABLE,
    NAV_MARGIN,
    NAVIGATE,
    PICK,
    PLACE,
    ROBOT,
    YAW,
    corners_of,
    rect_pose,
)

if TYPE_CHECKING:
    from tamp_ll.domains.planar.world import PlanarDomain


def step(
    domain: PlanarDomain, state: State, ground_op: GroundOperator, params: np.ndarray
) -> State | None:
    """Execute NavigateTo / Pick / Place; None on collision or unmet controller rule."""
    name = ground_op.controller.name
    if name == NAVIGATE.name:
        return navigate(domain, state, ground_op.objects[0], params)
    if name == PICK.name:
        return pick(domain, state, ground_op.objects[0], params)
    if name == PLACE.name:
        return place(domain, state, ground_op.objects[0], ground_op.objects[1], params)
    raise ValueError(f"unknown controller {name}")


def held_object(state: State) -> Object | None:
    """The carried object, if any."""
    for obj in state.objects_of_type(MOVABLE):
        if state[obj][HELD] > 0.5:
            return obj
    return None


def nav_target(state: State, obj: Object, params: np.ndarray) -> np.ndarray:
    """World position of the NavigateTo target."""
    x, y, w, l, yaw = rect_pose(state[obj])
    local = np.array([params[0] * (w / 2 + NAV_MARGIN), params[1] * (l / 2 + NAV_MARGIN)])
    return geo.from_frame(local, np.array([x, y]), yaw)


def navigate(domain: PlanarDomain, state: State, obj: Object, params: np.ndarray) -> State | None:
    """NavigateTo: drive to the target facing the object, carrying what the gripper holds."""
    robot = state[ROBOT]
    target = domain.nav_target(state, obj, params)
    if geo.disc_hits_wall(target, geo.ROBOT_RADIUS):
        return None
    center = state[obj][:2]
    if np.linalg.norm(center - target) < 1e-9:
        return None
    yaw = math.atan2(center[1] - target[1], center[0] - target[0])
    world = CollisionWorld.of(state)
    if world.disc_collides(target):
        return None
    new_robot = robot.copy()
    new_robot[:3] = (target[0], target[1], yaw)
    updates = {ROBOT: new_robot}
    held = domain.held_object(state)
    if held is not None:
        moved = carry(state[held], robot, new_robot)
        corners = corners_of(moved)
        if not geo.polygon_in_room(corners) or world.polygon_collides(corners):
            return None
        tip = geo.gripper_tip(target[0], target[1], yaw, float(robot[EXTENSION_IDX]))
        if world.segment_collides(geo.gripper_base(target[0], target[1], yaw), tip):
            return None
        updates[held] = moved
    return state.with_updates(updates)


def carry(vec: np.ndarray, old_robot: np.ndarray, new_robot: np.ndarray) -> np.ndarray:
    """Move a carried rectangle rigidly with the robot base."""
    local = geo.to_frame(vec[:2], old_robot[:2], float(old_robot[2]))
    moved = vec.copy()
    moved[:2] = geo.from_frame(local, new_robot[:2], float(new_robot[2]))
    moved[YAW] = geo.wrap_angle(float(vec[YAW] - old_robot[2] + new_robot[2]))
    return moved


def pick(domain: PlanarDomain, state: State, obj: Object, params: np.ndarray) -> State | None:
    """Pick: grasp the object at the gripper tip and turn it by theta about the tip."""
    robot = state[ROBOT]
    if robot[HAND_EMPTY_IDX] < 0.5 or state[obj][HELD] > 0.5:
        return None
    extension, theta = float(params[0]), float(params[1])
    rx, ry, ryaw = float(robot[0]), float(robot[1]), float(robot[2])
    tip = geo.gripper_tip(rx, ry, ryaw, extension)
    x, y, w, l, yaw = rect_pose(state[obj])
    if not geo.point_in_rect(tip, x, y, w, l, yaw):
        return None
    if not domain.pick_allowed(state, obj, geo.to_frame(tip, np.array([x, y]), yaw), theta):
        return None
    world = CollisionWorld.of(state)
    if world.segment_collides(geo.gripper_base(rx, ry, ryaw), tip, ignore=obj):
        return None
    moved = state[obj].copy()
    moved[:2] = tip + geo.rotation(theta) @ (np.array([x, y]) - tip)
    moved[YAW] = geo.wrap_angle(yaw + theta)
    moved[HELD] = 1.0
    corners = corners_of(moved)
    if not geo.polygon_in_room(corners) or world.polygon_collides(corners, ignore=obj):
        return None
    if geo.disc_hits_rect(robot[:2], geo.ROBOT_RADIUS, *rect_pose(moved)):
        return None
    new_robot = robot.copy()
    new_robot[HAND_EMPTY_IDX] = 0.0
    new_robot[EXTENSION_IDX] = extension
    return state.with_updates({ROBOT: new_robot, obj: moved})


def place_pose(state: State, obj: Object, extension: float) -> np.ndarray:
    """Feature vector of the carried object after moving the gripper to `extension`."""
    robot = state[ROBOT]
    shift = geo.GRIPPER_MAX_LENGTH * (extension - float(robot[EXTENSION_IDX]))
    moved = state[obj].copy()
    moved[:2] = moved[:2] + shift * geo.heading(float(robot[2]))
    return moved


def place(
    domain: PlanarDomain, state: State, obj: Object, container: Object, params: np.ndarray
) -> State | None:
    """Place: slide the gripper to `extension` and let go; the object must end In."""
    robot = state[ROBOT]
    if state[obj][HELD] < 0.5:
        return None
    extension = float(params[0])
    moved = domain.place_pose(state, obj, extension)
    moved[HELD] = 0.0
    corners = corners_of(moved)
    world = CollisionWorld.of(state)
    if not geo.polygon_in_room(corners) or world.polygon_collides(corners):
        return None
    if geo.disc_hits_rect(robot[:2], geo.ROBOT_RADIUS, *rect_pose(moved)):
        return None
    rx, ry, ryaw = float(robot[0]), float(robot[1]), float(robot[2])
    tip = geo.gripper_tip(rx, ry, ryaw, extension)
    if world.segment_collides(geo.gripper_base(rx, ry, ryaw), tip):
        return None
    new_robot = robot.copy()
    new_robot[HAND_EMPTY_IDX] = 1.0
    new_robot[EXTENSION_IDX] = 0.0
    next_state = state.with_updates({ROBOT: new_robot, obj: moved})
    if not domain.contains(next_state, obj, container):
        return None
    return next_state

"""The reach check of Grasp and Place* (docs/household.md, "Reach").

The arm proxy is the segment from the shoulder to a wrist point outside the target, then the
hand's straight approach from there. The approach goes up, over the target's top, or else
horizontally out through a side of the target's footprint that faces the shoulder; at least
APPROACH_MIN long, at most APPROACH_MAX, APPROACH_CLEARANCE clear of the target's box.
"""

from __future__ import annotations

import numpy as np

from tamp_ll.core.structs import Object, State
from tamp_ll.domains.household import geometry as geo
from tamp_ll.domains.household.catalog import ROBOT
from tamp_ll.domains.household.kinematics import in_reach, shoulder, upright_box
from tamp_ll.domains.household.physics import PARKED, PhysicsWorld

APPROACH_MIN = 0.05
APPROACH_MAX = 0.8
APPROACH_CLEARANCE = 0.02


def approach_paths(
    state: State, target: Object, hand: np.ndarray, box: geo.Box
) -> list[np.ndarray]:
    """Candidate approach paths (hand + path = the wrist point outside `target`) of a
    hand at `hand` holding a body with box `box`: straight up over the target's top,
    then out through each side of the target's footprint that faces the shoulder (a
    cabinet's front, a bed's long side), nearest the shoulder's direction first."""
    tbox = upright_box(state[target])
    bottom = float(geo.corners(box)[:, 2].min())
    top = float(tbox.center[2] + tbox.half[2])
    paths = [np.array([0.0, 0.0, max(APPROACH_MIN, top + APPROACH_CLEARANCE - bottom)])]
    rotation = geo.rot2(tbox.yaw)
    towards = rotation.T @ (shoulder(state[ROBOT])[:2] - np.asarray(hand)[:2])
    local = geo.to_frame(np.asarray(box.center), tbox.center, tbox.yaw)[:2]
    bound = tbox.half[:2] + float(np.hypot(*box.half[:2])) + APPROACH_CLEARANCE
    sides = []
    for axis in range(2):
        sign = 1.0 if towards[axis] > 0 else -1.0
        if abs(float(towards[axis])) < 1e-9:
            continue
        length = max(APPROACH_MIN, sign * float(bound[axis]) - float(local[axis]) * sign)
        if length <= APPROACH_MAX:
            normal = np.zeros(2)
            normal[axis] = sign
            sides.append((-abs(float(towards[axis])), rotation @ normal * length))
    for _, path in sorted(sides, key=lambda side: side[0]):
        paths.append(np.array([path[0], path[1], 0.0]))
    return paths


def approach_clear(
    world: PhysicsWorld,
    state: State,
    target: Object,
    obj: Object,
    hand: np.ndarray,
    box: geo.Box,
) -> bool:
    """Some approach path is free: the hand and `obj` (at `box`) swept along it, and the
    arm segment from the shoulder to its wrist point."""
    body = world.body_of[obj]
    robot = state[ROBOT]
    arm_start = shoulder(robot)
    identity = np.array([0.0, 0.0, 0.0, 1.0])
    quat = np.asarray(box.quat if box.quat is not None else geo.yaw_quat(box.yaw))
    ignored = {world.robot_body, world.hand_body, body}
    for path in approach_paths(state, target, hand, box):
        wrist = np.asarray(hand) + path
        if not in_reach(robot, wrist):
            continue
        moves = [(body, np.asarray(box.center), quat), (world.hand_body, hand, identity)]
        world.move(obj, box.center, quat)
        if world.sweep_collides(moves, path, set()):
            continue
        # The arm segment ends where the hand starts its approach: the hand and what it
        # holds are not in its way.
        world.set_pose(body, np.array(PARKED), quat)
        world.set_pose(world.hand_body, np.array(PARKED), identity)
        if not world.segment_blocked(arm_start, wrist, ignored):
            return True
    return False

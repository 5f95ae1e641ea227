"""The planar aux signals: the observable geometry a sampler's aux head predicts.

Per controller, what its params are meant to achieve, in world and object frames
(docs/architecture.md, "Learning"): NavigateTo's target base position and its distance to
the object's reference point, Pick's gripper tip, Place's placed centre. `aux_signals_batch`
is the same computation for many params in one NumPy pass (the mixture scores a batch of
candidates with it). A domain's own rules enter through its `nav_reference`, `nav_target`
and `place_pose`.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from tamp_ll.core.structs import GroundOperator, State
from tamp_ll.domains.planar import geometry as geo
from tamp_ll.domains.planar.types import (
    EXTENSION_IDX,
    NAV_MARGIN,
    NAVIGATE,
    PICK,
    PLACE,
    ROBOT,
    YAW,
    rect_pose,
)

if TYPE_CHECKING:
    from tamp_ll.domains.planar.world import PlanarDomain


def aux_signals(
    domain: PlanarDomain, state: State, ground_op: GroundOperator, params: np.ndarray
) -> np.ndarray:
    """Intended geometric effects (7 for NavigateTo, 4 for Pick and Place)."""
    params = ground_op.controller.clip(params)
    name = ground_op.controller.name
    if name == NAVIGATE.name:
        obj = ground_op.objects[0]
        vec = state[obj]
        target = domain.nav_target(state, obj, params)
        target_local = geo.to_frame(target, vec[:2], float(vec[YAW]))
        nearest = domain.nav_reference(state, obj, target_local)
        distance = float(np.linalg.norm(target_local - nearest))
        return np.concatenate([[distance], nearest, target, target_local])
    robot = state[ROBOT]
    if name == PICK.name:
        vec = state[ground_op.objects[0]]
        tip = geo.gripper_tip(float(robot[0]), float(robot[1]), float(robot[2]), float(params[0]))
        return np.concatenate([tip, geo.to_frame(tip, vec[:2], float(vec[YAW]))])
    if name == PLACE.name:
        obj, container = ground_op.objects
        center = domain.place_pose(state, obj, float(params[0]))[:2]
        cvec = state[container]
        return np.concatenate([center, geo.to_frame(center, cvec[:2], float(cvec[YAW]))])
    raise ValueError(f"unknown controller {name}")


def aux_signals_batch(
    domain: PlanarDomain, state: State, ground_op: GroundOperator, params: np.ndarray
) -> np.ndarray | None:
    """`aux_signals` of many params at once: the mixture scores a batch of candidates."""
    controller = ground_op.controller
    params = np.clip(np.atleast_2d(params), controller.low_array, controller.high_array)
    name = controller.name
    if name == NAVIGATE.name:
        obj = ground_op.objects[0]
        vec = state[obj]
        x, y, w, l, yaw = rect_pose(vec)
        center, turn = np.array([x, y]), geo.rotation(yaw)
        local = params[:, :2] * np.array([w / 2 + NAV_MARGIN, l / 2 + NAV_MARGIN])
        target = center + local @ turn.T
        target_local = (target - center) @ turn
        nearest = np.stack([domain.nav_reference(state, obj, t) for t in target_local])
        distance = np.linalg.norm(target_local - nearest, axis=1)
        return np.concatenate([distance[:, None], nearest, target, target_local], axis=1)
    if name == PICK.name:
        robot, vec = state[ROBOT], state[ground_op.objects[0]]
        reach = geo.ROBOT_RADIUS + geo.GRIPPER_MAX_LENGTH * params[:, 0]
        tip = robot[:2] + reach[:, None] * geo.heading(float(robot[2]))
        local = (tip - vec[:2]) @ geo.rotation(float(vec[YAW]))
        return np.concatenate([tip, local], axis=1)
    if name == PLACE.name:
        obj, container = ground_op.objects
        robot = state[ROBOT]
        shift = geo.GRIPPER_MAX_LENGTH * (params[:, 0] - float(robot[EXTENSION_IDX]))
        center = state[obj][:2] + shift[:, None] * geo.heading(float(robot[2]))
        cvec = state[container]
        local = (center - cvec[:2]) @ geo.rotation(float(cvec[YAW]))
        return np.concatenate([center, local], axis=1)
    return None  # another controller (a subclass's): the per-row form


def aux_distance(
    domain: PlanarDomain, state: State, ground_op: GroundOperator, params: np.ndarray
) -> float:
    """One geometric label: how far the intended point is from its reference.

    NavigateTo: the target base position to the nearest point of the object (a cup's
    handle edge, a tray's nearer pocket); Pick: the gripper tip to the object's nearest
    boundary point; Place: the placed centre to the container's (its nearer pocket). The
    "distance" ablation of the mixture weighting learns this single label.
    """
    params = ground_op.controller.clip(params)
    name = ground_op.controller.name
    if name == NAVIGATE.name:
        return float(domain.aux_signals(state, ground_op, params)[0])
    if name == PICK.name:
        obj = ground_op.objects[0]
        robot = state[ROBOT]
        point = geo.gripper_tip(float(robot[0]), float(robot[1]), float(robot[2]), float(params[0]))
    elif name == PLACE.name:
        obj = ground_op.objects[1]
        point = domain.place_pose(state, ground_op.objects[0], float(params[0]))[:2]
    else:
        return math.nan
    vec = state[obj]
    local = geo.to_frame(point, vec[:2], float(vec[YAW]))
    return float(np.linalg.norm(local - domain.nav_reference(state, obj, local)))


# ----- problem generation helpers -------------------------------------------------

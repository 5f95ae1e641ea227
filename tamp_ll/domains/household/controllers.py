"""The household controllers: teleports checked by the pybullet world (docs/household.md,
"Controllers").

`HouseholdControllers` owns the domain's one pybullet client (DIRECT mode, connected on first
use, dropped when pickled), the settle's cap and why the last step failed. `step` is a
function of (state, op, params): every check syncs the world to the state first.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from tamp_ll.core.structs import GroundOperator, Object, State
from tamp_ll.domains.household import bodies
from tamp_ll.domains.household import geometry as geo
from tamp_ll.domains.household.catalog import (
    BASE_X,
    BASE_YAW,
    DUSTY_IDX,
    EXTENTS,
    HAND,
    HAND_EMPTY,
    HELD_IDX,
    LOCKED_IDX,
    MOVABLE,
    OPEN_IDX,
    POS,
    QUAT,
    ROBOT,
    spec_of,
)
from tamp_ll.domains.household.kinematics import (
    base_in_room,
    box_of,
    carried_pose,
    grasp_point,
    hand_home,
    held_object,
    in_reach,
    nav_base,
    nav_offset_from_target_frame,
    release_pose,
    target_frame_nav,
    upright_box,
    yaw_of,
)
from tamp_ll.domains.household.physics import (
    FRESH_AFTER,
    FRESH_DROP,
    HAND_RADIUS,
    HOLD_STEPS,
    HOLD_TILT,
    HOLD_TILTED_STEPS,
    HOLD_TOL,
    TIME_STEP,
    PhysicsWorld,
    panel_world_pose,
)
from tamp_ll.domains.household.reach import approach_clear
from tamp_ll.domains.household.symbolic import (
    ABSTRACT_CONTROLLERS,
    CLEAN,
    GRASP,
    LOCK,
    NAVIGATE,
    OPEN,
    PLACE_CONTROLLERS,
    PLACE_NEXT_TO,
    placement_holds,
    reachable,
)

GRASP_DISTANCE = 0.05  # assisted grasp: hand centre this close to the object's box
# The hand may touch the object it grasps, not start inside it: their closest-point
# distance may be negative by at most this (pybullet's contact margin).
HAND_INSIDE_TOL = 0.001
# Open / Close check the panel at this many poses along its swing (a fridge door: 7.5 deg).
PANEL_SWING_STEPS = 12
DISPLACEMENT_TOL = 0.01  # other movables may move this much while an object settles
PENETRATION_TOL = 0.005  # after settling, deeper contact than this is interpenetration
# Clean wipes with the rag pressed flat under the hand: the hand over the rag's face, its
# underside at most this far above the rag's top (the hand may not press into it: it would
# start inside the object it grasps, HAND_INSIDE_TOL). Grasp takes
# any hold within GRASP_DISTANCE, so a rag pinched by its edge or held from above passes
# the grasp and fails every Clean after it (docs/household.md, polishing_furniture).
WIPE_GAP = 0.01
LAYOUT_CACHE = "household_layout"  # state.cache key of the built scene (physics.py)
IDENTITY_QUAT = (0.0, 0.0, 0.0, 1.0)


def upright(quat: np.ndarray) -> bool:
    """A body's up axis within HOLD_TILT of vertical."""
    x, y = float(quat[0]), float(quat[1])
    return 1.0 - 2.0 * (x * x + y * y) >= math.cos(HOLD_TILT)


def pressed_flat(state: State, tool: Object) -> bool:
    """The hand is over the held tool's face, touching its top (a wiping hold)."""
    vec = state[tool]
    local = geo.to_frame(state[ROBOT][HAND], vec[POS], yaw_of(vec))
    half = vec[EXTENTS] / 2
    over = bool(np.all(np.abs(local[:2]) <= half[:2]))
    return over and float(local[2]) - float(half[2]) - HAND_RADIUS <= WIPE_GAP


class HouseholdControllers:
    """NavigateTo, Grasp, Place*, Open, Close, Lock and Clean on one pybullet world."""

    def __init__(self, settle_steps: int) -> None:
        # The settle's cap: a released object not at rest after this many steps fails.
        if int(settle_steps) < 1:
            raise ValueError(f"settle_steps must be >= 1, got {settle_steps}")
        self.settle_steps = int(settle_steps)
        self.last_failure: str | None = None  # why the last failed step failed
        self._physics: PhysicsWorld | None = None

    # ----- lifecycle: one pybullet client, reconnected after unpickling -----------------
    @property
    def physics(self) -> PhysicsWorld:
        """The pybullet world (connected on first use)."""
        if self._physics is None:
            self._physics = PhysicsWorld()
        return self._physics

    def __getstate__(self) -> dict[str, Any]:
        state = self.__dict__.copy()
        state["_physics"] = None
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)

    def close(self) -> None:
        """Disconnect the pybullet client (a later call reconnects)."""
        if self._physics is not None:
            self._physics.close()
            self._physics = None

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:  # interpreter shutdown may have freed pybullet
            pass

    # ----- dispatch ---------------------------------------------------------------------
    def _fail(self, reason: str) -> None:
        """Record why the last step failed (for diagnostics and tests) and fail."""
        self.last_failure = reason

    def step(self, state: State, ground_op: GroundOperator, params: np.ndarray) -> State | None:
        """Run one controller; None when it fails."""
        name = ground_op.controller.name
        objs = ground_op.objects
        params = np.asarray(params, dtype=float)
        if name == NAVIGATE.name:
            target_frame = target_frame_nav(ground_op.controller.param_names)
            result = self._navigate(state, objs[0], params, target_frame)
        elif name == GRASP.name:
            result = self._grasp(state, objs[0], objs[1], params)
        elif name in PLACE_CONTROLLERS:
            result = self._place(state, name, objs, params)
        elif name in ABSTRACT_CONTROLLERS:
            result = self._abstract_step(state, name, objs)
        else:
            raise ValueError(f"unknown controller {name}")
        key = state.cache.get(LAYOUT_CACHE)
        if result is not None and key is not None:
            # Static bodies never move, so the built scene carries over to the next state.
            result.cache[LAYOUT_CACHE] = key
        return result

    # ----- checks -----------------------------------------------------------------------
    def base_collides(self, state: State, x: float, y: float, yaw: float) -> bool:
        """The base at (x, y, yaw) penetrates a body (the hand-crafted rejection test)."""
        world = self.physics
        world.sync(state)
        world.place_robot(x, y, yaw)
        return world.collides(world.robot_body, {world.hand_body})

    def _carry_collides(
        self, obj: Object, position: np.ndarray, quat: np.ndarray, hand: np.ndarray
    ) -> bool:
        world = self.physics
        body = world.body_of[obj]
        world.move(obj, position, quat)
        world.set_pose(world.hand_body, hand, np.array(IDENTITY_QUAT))
        return world.collides(body, {world.hand_body}) or world.collides(world.hand_body, {body})

    def panel_collides(self, state: State, target: Object, changed: np.ndarray) -> bool:
        """The panel hits the robot, its hand or any other body on its way to `changed`'s
        pose (intermediate poses along the swing, then the end pose)."""
        world = self.physics
        world.sync(state)
        panel = world.panel_of[target]
        kind = spec_of(target).kind
        ignored = {world.body_of[target]}
        poses = [
            panel_world_pose(changed, kind, k / PANEL_SWING_STEPS)
            for k in range(1, PANEL_SWING_STEPS)
        ]
        hit = False
        for _, position, quat in [*poses, panel_world_pose(changed, kind)]:
            world.set_pose(panel, position, quat)
            if world.collides(panel, ignored):
                hit = True
                break
        world.invalidate()
        return hit

    def free_drift(self, state: State, seconds: float) -> float:
        """Largest displacement (m) of any object not held over `seconds` of free simulation
        from `state` (the hand parked): a state at rest drifts a fraction of a millimetre."""
        world = self.physics
        world.invalidate()
        world.sync(state)
        movables = state.objects_of_type(MOVABLE)
        watched = [world.body_of[o] for o in movables if state[o][HELD_IDX] < 0.5]
        steps = max(1, round(seconds / TIME_STEP))
        return world.free_drift(watched, steps, [world.body_of[o] for o in movables])

    def hold_drift(self, state: State, steps: int = HOLD_STEPS) -> float:
        """Largest displacement (m) of any object not held over `steps` of simulation from
        `state` as every step starts it (physics.py, "At rest")."""
        world = self.physics
        world.invalidate()
        world.sync(state)
        movables = state.objects_of_type(MOVABLE)
        watched = [world.body_of[o] for o in movables if state[o][HELD_IDX] < 0.5]
        return world.free_drift(watched, steps, [world.body_of[o] for o in movables])

    # ----- controllers ------------------------------------------------------------------
    def _navigate(
        self, state: State, obj: Object, params: np.ndarray, target_frame: bool
    ) -> State | None:
        """Teleport the base to the params' pose (world offset, or target frame: kinematics.py)."""
        x, y, yaw = nav_base(state, obj, params, target_frame)
        offset = nav_offset_from_target_frame(state, obj, params) if target_frame else params
        if math.hypot(float(offset[0]), float(offset[1])) < 1e-9:
            return self._fail("navigate: zero offset")
        if not base_in_room(state, x, y) or self.base_collides(state, x, y, yaw):
            return self._fail("navigate: base outside the room or colliding")
        robot = state[ROBOT].copy()
        updates: dict[Object, np.ndarray] = {}
        held = held_object(state)
        if held is None:
            robot[HAND] = hand_home(x, y)
        else:
            position, quat, hand = carried_pose(state, held, x, y, yaw)
            if self._carry_collides(held, position, quat, hand):
                return self._fail("navigate: carried object collides")
            vec = state[held].copy()
            vec[POS], vec[QUAT] = position, quat
            updates[held] = vec
            robot[HAND] = hand
        robot[BASE_X], robot[BASE_X + 1], robot[BASE_YAW] = x, y, yaw
        updates[ROBOT] = robot
        return state.with_updates(updates)

    def _grasp(
        self, state: State, obj: Object, support: Object, params: np.ndarray
    ) -> State | None:
        robot, vec = state[ROBOT], state[obj]
        if robot[HAND_EMPTY] < 0.5 or vec[HELD_IDX] > 0.5:
            return self._fail("grasp: hand not empty")
        hand = grasp_point(state, obj, params)
        if not in_reach(robot, hand):
            return self._fail("grasp: out of reach")
        if geo.point_box_distance(hand, upright_box(vec)) > GRASP_DISTANCE:
            return self._fail("grasp: hand too far from the object")
        world = self.physics
        world.sync(state)
        body = world.body_of[obj]
        identity = np.array([0.0, 0.0, 0.0, 1.0])
        world.set_pose(world.hand_body, hand, identity)
        if world.collides(world.hand_body, {body}):
            return self._fail("grasp: hand collides")
        if world.penetration(world.hand_body, body) > HAND_INSIDE_TOL:
            return self._fail("grasp: hand inside the object")
        # Extraction: the object and the hand leave along a free approach path.
        if not approach_clear(world, state, support, obj, hand, box_of(vec)):
            return self._fail("grasp: no free approach or extraction")
        # Carried upright at the grasp's yaw, over the base.
        gripped = vec.copy()
        gripped[QUAT] = geo.yaw_quat(yaw_of(vec))
        gripped[HELD_IDX] = 1.0
        held_robot = robot.copy()
        held_robot[HAND] = hand
        held_robot[HAND_EMPTY] = 0.0
        grasped = state.with_updates({obj: gripped, ROBOT: held_robot})
        x, y, yaw = float(robot[BASE_X]), float(robot[BASE_X + 1]), float(robot[BASE_YAW])
        position, quat, carried_hand = carried_pose(grasped, obj, x, y, yaw)
        if self._carry_collides(obj, position, quat, carried_hand):
            return self._fail("grasp: carry pose collides")
        gripped[POS], gripped[QUAT] = position, quat
        held_robot[HAND] = carried_hand
        return state.with_updates({obj: gripped, ROBOT: held_robot})

    def _place(
        self, state: State, name: str, objs: tuple[Object, ...], params: np.ndarray
    ) -> State | None:
        obj, target = objs[0], objs[1]
        if state[obj][HELD_IDX] < 0.5:
            return self._fail("place: not holding")
        center, yaw, hand = release_pose(state, obj, target, params)
        robot = state[ROBOT]
        if not in_reach(robot, hand):
            return self._fail("place: out of reach")
        world = self.physics
        world.sync(state)
        body = world.body_of[obj]
        quat = geo.yaw_quat(yaw)
        identity = np.array([0.0, 0.0, 0.0, 1.0])
        world.move(obj, center, quat)
        world.set_pose(world.hand_body, hand, identity)
        if world.collides(body, {world.hand_body}):
            return self._fail("place: released object collides")
        if world.collides(world.hand_body, {body}):
            return self._fail("place: hand collides at release")
        approach_target = objs[2] if name == PLACE_NEXT_TO.name else target
        released = geo.Box(center, yaw, state[obj][EXTENTS].copy())
        if not approach_clear(world, state, approach_target, obj, hand, released):
            return self._fail("place: no free approach")
        # Physics from a clean snapshot: restore, reset every pose, release, settle to rest.
        world.invalidate()
        world.sync(state)
        world.move(obj, center, quat)
        movables = [world.body_of[o] for o in state.objects_of_type(MOVABLE)]
        fresh = world.drop_height(body) > FRESH_DROP  # a fall: the fresh world's result
        if not fresh:
            at_rest = world.settle(self.settle_steps, movables, supported=(body,))
            fresh = world.settled_steps > FRESH_AFTER  # a long tumble all the same
        if fresh:
            world.rebuild()
            world.sync(state)
            world.move(obj, center, quat)
            body = world.body_of[obj]
            movables = [world.body_of[o] for o in state.objects_of_type(MOVABLE)]
            at_rest = world.settle(self.settle_steps, movables, supported=(body,))
        if not at_rest:
            return self._fail("place: not at rest")
        updates: dict[Object, np.ndarray] = {}
        for other in state.objects_of_type(MOVABLE):
            if other == obj:
                continue
            position, _ = world.pose(world.body_of[other])
            if np.linalg.norm(position - state[other][POS]) > DISPLACEMENT_TOL:
                return self._fail("place: another object displaced")
        if world.collides(body, {world.hand_body}, tol=PENETRATION_TOL):
            return self._fail("place: interpenetration after settling")
        position, settled_quat = world.pose(body)
        placed = state[obj].copy()
        placed[POS], placed[QUAT] = position, settled_quat
        placed[HELD_IDX] = 0.0
        free_robot = robot.copy()
        free_robot[HAND] = hand_home(float(robot[BASE_X]), float(robot[BASE_X + 1]))
        free_robot[HAND_EMPTY] = 1.0
        updates[obj] = placed
        updates[ROBOT] = free_robot
        result = state.with_updates(updates)
        if not placement_holds(result, name, objs):
            return self._fail("place: relation does not hold")
        steps = HOLD_STEPS if upright(settled_quat) else HOLD_TILTED_STEPS
        if self.hold_drift(result, steps) > HOLD_TOL:
            return self._fail("place: not at rest from the stored poses")
        return result

    def _abstract_step(self, state: State, name: str, objs: tuple[Object, ...]) -> State | None:
        target = objs[0]
        vec = state[target]
        if not reachable(state, target):
            return self._fail("abstract: target not reachable")
        robot = state[ROBOT]
        if name == CLEAN.name:
            tool = objs[1]
            if state[tool][HELD_IDX] < 0.5 or vec[DUSTY_IDX] < 0.5:
                return self._fail("clean: no rag or not dusty")
            if not pressed_flat(state, tool):
                return self._fail("clean: the rag is not pressed flat under the hand")
            cleaned = vec.copy()
            cleaned[DUSTY_IDX] = 0.0
            return state.with_updates({target: cleaned})
        if robot[HAND_EMPTY] < 0.5:
            return self._fail("abstract: hand not empty")
        if name == LOCK.name:
            if vec[OPEN_IDX] > 0.5 or vec[LOCKED_IDX] > 0.5:
                return self._fail("lock: open or locked")
            locked = vec.copy()
            locked[LOCKED_IDX] = 1.0
            return state.with_updates({target: locked})
        # Open / Close: the panel must be able to swing into its new pose.
        kind = spec_of(target).kind
        want_open = name == OPEN.name
        if bodies.panel_pose(kind, vec[EXTENTS], want_open) is None:
            return self._fail("open/close: no panel")
        if (vec[OPEN_IDX] > 0.5) == want_open:
            return self._fail("open/close: already so")
        changed = vec.copy()
        changed[OPEN_IDX] = 1.0 if want_open else 0.0
        result = state.with_updates({target: changed})
        if self.panel_collides(state, target, changed):
            return self._fail("open/close: panel collides")
        return result

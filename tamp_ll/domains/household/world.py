"""The household world: symbolic model, teleport controllers checked by physics, features.

Every family subclasses `HouseholdDomain` and only supplies a problem generator; the
controllers, operators, predicates, features and the hand-crafted samplers are shared, so a
generic sampler per controller pools across families (docs/household.md).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from tamp_ll.core.interfaces import Domain, PlanStep
from tamp_ll.core.structs import (
    Controller,
    GroundAtom,
    GroundOperator,
    LiftedAtom,
    Object,
    Operator,
    Predicate,
    State,
    Task,
    Type,
    Variable,
)
from tamp_ll.domains.household import bodies
from tamp_ll.domains.household import geometry as geo
from tamp_ll.domains.household.catalog import (
    ABSTRACT_TYPES,
    BASE_X,
    BASE_YAW,
    CONCRETE_TYPES,
    CONTAINER,
    DUSTY_IDX,
    ENTITY,
    EXTENTS,
    FLOOR,
    FURNITURE,
    GEOMETRY_DIM,
    GEOMETRY_FEATURES,
    HAND,
    HAND_EMPTY,
    HELD_IDX,
    LOCKABLE,
    LOCKED_IDX,
    MOVABLE,
    OPEN_IDX,
    POS,
    QUAT,
    RAG,
    ROBOT,
    ROBOT_FEATURES,
    spec_of,
)
from tamp_ll.domains.household.physics import (
    HAND_RADIUS,
    PARKED,
    ROBOT_HEIGHT,
    ROBOT_RADIUS,
    TIME_STEP,
    PhysicsWorld,
    panel_world_pose,
)

# ----- robot and controller constants (docs/household.md, "Controllers") ----------------
SHOULDER_HEIGHT = 0.7  # the arm reaches ARM_REACH around this point above the base centre
ARM_REACH = 1.1
# Reachable(o): o's box (a lockable's handle or latch) this close to the shoulder; less than
# ARM_REACH, so that some hand positions on or in o are within reach.
REACHABLE_DISTANCE = 0.85
GRASP_DISTANCE = 0.05  # assisted grasp: hand centre this close to the object's box
# The hand may touch the object it grasps, not start inside it: their closest-point
# distance may be negative by at most this (pybullet's contact margin).
HAND_INSIDE_TOL = 0.001
# Reach (docs/household.md, "Reach"): the arm proxy is the segment from the shoulder to a
# wrist point outside the target, then the hand's straight approach from there. The approach
# goes up, over the target's top, or else horizontally out through a side of the target's
# footprint that faces the shoulder; at least APPROACH_MIN long, at most APPROACH_MAX,
# APPROACH_CLEARANCE clear of the target's box.
APPROACH_MIN = 0.05
APPROACH_MAX = 0.8
APPROACH_CLEARANCE = 0.02
# Open / Close check the panel at this many poses along its swing (a fridge door: 7.5 deg).
PANEL_SWING_STEPS = 12
CARRY_GAP = 0.05  # a carried object rides this far above the robot's top
HAND_HOME_HEIGHT = ROBOT_HEIGHT + HAND_RADIUS + 0.01  # empty hand, above the base centre
DROP_HEIGHT = 0.005  # hand-crafted placements release the object this far above the face
DISPLACEMENT_TOL = 0.01  # other movables may move this much while an object settles
PENETRATION_TOL = 0.005  # after settling, deeper contact than this is interpenetration
NAV_DISTANCE = (0.15, 2.0)  # hand-crafted NavigateTo: distance and angle around the target
NAV_TRIES = 50  # hand-crafted NavigateTo: base-collision rejections before giving up
GRASP_OFFSET_HIGH = (0.2, 0.2, 0.2)  # hand-crafted Grasp: U[-.2,.2]^2 x U[0,.2]
PLACE_OFFSET_BOUND = (2.0, 2.0, 1.0)  # Place* boxes: release offset from the target centre
# Clean wipes with the rag pressed flat under the hand: the hand over the rag's face, its
# underside at most this far above the rag's top (the hand may not press into it: it would
# start inside the object it grasps, HAND_INSIDE_TOL). Grasp takes
# any hold within GRASP_DISTANCE, so a rag pinched by its edge or held from above passes
# the grasp and fails every Clean after it (docs/household.md, polishing_furniture).
WIPE_GAP = 0.01

NAVIGATE = Controller("NavigateTo", ("dx", "dy"), (-2.0, -2.0), (2.0, 2.0))
GRASP = Controller(
    "Grasp",
    ("dx", "dy", "dz"),
    (-GRASP_OFFSET_HIGH[0], -GRASP_OFFSET_HIGH[1], 0.0),
    GRASP_OFFSET_HIGH,
)
_PLACE_LOW = tuple(-v for v in PLACE_OFFSET_BOUND)
PLACE_ON_TOP = Controller("PlaceOnTop", ("dx", "dy", "dz"), _PLACE_LOW, PLACE_OFFSET_BOUND)
PLACE_INSIDE = Controller("PlaceInside", ("dx", "dy", "dz"), _PLACE_LOW, PLACE_OFFSET_BOUND)
PLACE_UNDER = Controller("PlaceUnder", ("dx", "dy", "dz"), _PLACE_LOW, PLACE_OFFSET_BOUND)
PLACE_NEXT_TO = Controller("PlaceNextTo", ("dx", "dy", "dz"), _PLACE_LOW, PLACE_OFFSET_BOUND)
OPEN = Controller("Open", (), (), ())
CLOSE = Controller("Close", (), (), ())
LOCK = Controller("Lock", (), (), ())
CLEAN = Controller("Clean", (), (), ())
PLACE_CONTROLLERS = (PLACE_ON_TOP.name, PLACE_INSIDE.name, PLACE_UNDER.name, PLACE_NEXT_TO.name)
ABSTRACT_CONTROLLERS = (OPEN.name, CLOSE.name, LOCK.name, CLEAN.name)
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

# ----- predicates ------------------------------------------------------------------------
HAND_EMPTY_P = Predicate("HandEmpty", ())
HOLDING = Predicate("Holding", (MOVABLE,))
REACHABLE = Predicate("Reachable", (ENTITY,))
# Always true in the abstraction. NavigateTo deletes it and every operator that consumes a
# Reachable atom restores it, so no two moves follow each other and no Reachable atom
# outlives the move that made it (docs/household.md, "Operators").
CAN_NAVIGATE = Predicate("CanNavigate", ())
ON_TOP = Predicate("OnTop", (MOVABLE, FURNITURE))
INSIDE = Predicate("Inside", (MOVABLE, CONTAINER))
UNDER = Predicate("Under", (MOVABLE, FURNITURE))
NEXT_TO = Predicate("NextTo", (MOVABLE, ENTITY))
IS_OPEN = Predicate("IsOpen", (ENTITY,))
IS_CLOSED = Predicate("IsClosed", (ENTITY,))
LOCKED = Predicate("Locked", (ENTITY,))
UNLOCKED = Predicate("Unlocked", (ENTITY,))
SUPPORTS = Predicate("Supports", (FURNITURE, ENTITY))  # a static body rests on furniture
DUSTY = Predicate("Dusty", (FURNITURE,))
POLISHED = Predicate("Polished", (FURNITURE,))
PREDICATES = (
    HAND_EMPTY_P, HOLDING, REACHABLE, CAN_NAVIGATE, ON_TOP, INSIDE, UNDER, NEXT_TO, SUPPORTS,
    IS_OPEN, IS_CLOSED, LOCKED, UNLOCKED, DUSTY, POLISHED,
)  # fmt: skip


def _atoms(*pairs: tuple[Predicate, tuple[Variable, ...]]) -> frozenset[LiftedAtom]:
    return frozenset(LiftedAtom(pred, args) for pred, args in pairs)


def _operators() -> tuple[Operator, ...]:
    o, s = Variable("o", MOVABLE), Variable("s", FURNITURE)
    c, t = Variable("c", CONTAINER), Variable("t", ENTITY)
    d, r = Variable("d", LOCKABLE), Variable("r", RAG)
    f = Variable("f", FURNITURE)
    nav = (CAN_NAVIGATE, ())
    empty = (HAND_EMPTY_P, ())

    def grasp(name: str, support: Variable, rest: Predicate, extra: tuple) -> Operator:
        pre = _atoms(empty, (REACHABLE, (o,)), (rest, (o, support)), *extra)
        return Operator(
            name,
            (o, support),
            pre,
            _atoms((HOLDING, (o,)), nav),
            _atoms(empty, (REACHABLE, (o,)), (rest, (o, support))),
            GRASP,
        )

    def place(name: str, args: tuple, target: Variable, adds: tuple, extra: tuple, ctl):
        return Operator(
            name,
            args,
            _atoms((HOLDING, (o,)), (REACHABLE, (target,)), *extra),
            _atoms(*adds, empty, nav),
            _atoms((HOLDING, (o,)), (REACHABLE, (target,))),
            ctl,
        )

    return (
        Operator("NavigateTo", (t,), _atoms(nav), _atoms((REACHABLE, (t,))), _atoms(nav), NAVIGATE),
        grasp("GraspFromSurface", s, ON_TOP, ()),
        grasp("GraspFromContainer", c, INSIDE, ((IS_OPEN, (c,)),)),
        place("PlaceOnTop", (o, s), s, ((ON_TOP, (o, s)),), (), PLACE_ON_TOP),
        place("PlaceInside", (o, c), c, ((INSIDE, (o, c)),), ((IS_OPEN, (c,)),), PLACE_INSIDE),
        place("PlaceUnder", (o, f), f, ((UNDER, (o, f)),), (), PLACE_UNDER),
        # PlaceNextTo lands o on s beside t, where s holds t up (a sink on its counter), and
        # needs s in reach. It does not promise OnTop(o, s) symbolically, so it is never a
        # shortcut to an OnTop goal; its step checks OnTop(o, s) all the same.
        place(
            "PlaceNextTo",
            (o, t, s),
            s,
            ((NEXT_TO, (o, t)),),
            ((SUPPORTS, (s, t)),),
            PLACE_NEXT_TO,
        ),
        Operator(
            "Open",
            (t,),
            _atoms(empty, (REACHABLE, (t,)), (IS_CLOSED, (t,))),
            _atoms((IS_OPEN, (t,)), nav),
            _atoms((REACHABLE, (t,)), (IS_CLOSED, (t,))),
            OPEN,
        ),
        # Close keeps Reachable and does not restore CanNavigate: the next step acts on what
        # is reachable here (Lock after closing a window) or the plan ends.
        Operator(
            "Close",
            (t,),
            _atoms(empty, (REACHABLE, (t,)), (IS_OPEN, (t,))),
            _atoms((IS_CLOSED, (t,))),
            _atoms((IS_OPEN, (t,))),
            CLOSE,
        ),
        Operator(
            "Lock",
            (d,),
            _atoms(empty, (REACHABLE, (d,)), (IS_CLOSED, (d,)), (UNLOCKED, (d,))),
            _atoms((LOCKED, (d,)), nav),
            _atoms((REACHABLE, (d,)), (UNLOCKED, (d,))),
            LOCK,
        ),
        Operator(
            "Clean",
            (f, r),
            _atoms((HOLDING, (r,)), (REACHABLE, (f,)), (DUSTY, (f,))),
            _atoms((POLISHED, (f,)), nav),
            _atoms((REACHABLE, (f,)), (DUSTY, (f,))),
            CLEAN,
        ),
    )


OPERATORS = _operators()


# ----- small helpers ---------------------------------------------------------------------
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


class HouseholdDomain(Domain):
    """Shared mechanics of the pybullet household families."""

    name = "household"
    sampler_namespace = "household"

    def __init__(self, settle_steps: int) -> None:
        # The settle's cap: a released object not at rest after this many steps fails.
        if int(settle_steps) < 1:
            raise ValueError(f"settle_steps must be >= 1, got {settle_steps}")
        self.settle_steps = int(settle_steps)
        self._physics: PhysicsWorld | None = None

    # ----- lifecycle: one pybullet client per instance, reconnected after unpickling ----
    @property
    def physics(self) -> PhysicsWorld:
        """This domain's pybullet world (connected on first use)."""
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

    # ----- symbolic model ---------------------------------------------------------------
    @property
    def types(self) -> tuple[Type, ...]:
        """Abstract and concrete types (all families share them)."""
        return ABSTRACT_TYPES + CONCRETE_TYPES

    @property
    def predicates(self) -> tuple[Predicate, ...]:
        """The household predicates."""
        return PREDICATES

    @property
    def operators(self) -> tuple[Operator, ...]:
        """NavigateTo, Grasp*, Place*, Open, Close, Lock, Clean."""
        return OPERATORS

    # ----- geometry of a state ----------------------------------------------------------
    @staticmethod
    def floor_of(state: State) -> Object:
        """The room's floor object."""
        return next(o for o in state.objects if o.type == FLOOR)

    @staticmethod
    def held_object(state: State) -> Object | None:
        """The carried object, if any."""
        for obj in state.objects_of_type(MOVABLE):
            if state[obj][HELD_IDX] > 0.5:
                return obj
        return None

    def reachable(self, state: State, obj: Object) -> bool:
        """Reachable(obj): its box (a lockable's handle or latch) near the shoulder."""
        return reach_distance(state[ROBOT], obj, state[obj]) <= REACHABLE_DISTANCE

    def lock_point_world(self, state: State, obj: Object) -> np.ndarray | None:
        """World position of a door's handle or a window's latch."""
        return lock_point_world(obj, state[obj])

    @staticmethod
    def local_corners(state: State, obj: Object, target: Object) -> np.ndarray:
        """Corners of `obj` in the frame of `target`."""
        tvec = state[target]
        return geo.to_frame(geo.corners(box_of(state[obj])), tvec[POS], yaw_of(tvec))

    def on_top(self, state: State, obj: Object, target: Object) -> bool:
        """OnTop(obj, target): resting on one of the target's support faces."""
        tvec = state[target]
        spec = spec_of(target)
        levels = bodies.levels_of(spec.kind, tvec[EXTENTS], spec.levels)
        faces = bodies.support_faces(spec.kind, tvec[EXTENTS], levels)
        if not faces:
            return False
        local = self.local_corners(state, obj, target)
        return any(geo.on_face(local, face) for face in faces)

    def inside(self, state: State, obj: Object, container: Object) -> bool:
        """Inside(obj, container): within the container's interior."""
        region = bodies.interior(spec_of(container).kind, state[container][EXTENTS])
        if region is None:
            return False
        return geo.in_region(self.local_corners(state, obj, container), region)

    def under(self, state: State, obj: Object, target: Object) -> bool:
        """Under(obj, target): on the floor beneath the target's underside."""
        tvec = state[target]
        height = bodies.clearance(spec_of(target).kind, tvec[EXTENTS])
        local = self.local_corners(state, obj, target)
        local[:, 2] += float(tvec[POS][2])  # measure heights from the floor
        return geo.under(local, tvec[EXTENTS] / 2, height)

    def next_to(self, state: State, obj: Object, target: Object) -> bool:
        """NextTo(obj, target): beside the target's footprint, at overlapping heights."""
        return geo.next_to(self.local_corners(state, obj, target), state[target][EXTENTS] / 2)

    # ----- abstraction ------------------------------------------------------------------
    def abstract(self, state: State) -> frozenset[GroundAtom]:
        """Atoms of a state (cached on it)."""
        cached = state.cache.get("household_atoms")
        if cached is not None:
            return cached
        robot = state[ROBOT]
        atoms: set[GroundAtom] = {GroundAtom(CAN_NAVIGATE, ())}
        if robot[HAND_EMPTY] > 0.5:
            atoms.add(GroundAtom(HAND_EMPTY_P, ()))
        statics = [o for o in state.objects_of_type(ENTITY) if not o.type.is_subtype_of(MOVABLE)]
        for obj in state.objects_of_type(ENTITY):
            vec = state[obj]
            if obj.type.is_subtype_of(MOVABLE) and vec[HELD_IDX] > 0.5:
                atoms.add(GroundAtom(HOLDING, (obj,)))
                continue
            if obj.type != FLOOR and self.reachable(state, obj):
                atoms.add(GroundAtom(REACHABLE, (obj,)))
            if obj.type.is_subtype_of(CONTAINER) or obj.type.is_subtype_of(LOCKABLE):
                atoms.add(GroundAtom(IS_OPEN if vec[OPEN_IDX] > 0.5 else IS_CLOSED, (obj,)))
            if obj.type.is_subtype_of(LOCKABLE):
                atoms.add(GroundAtom(LOCKED if vec[LOCKED_IDX] > 0.5 else UNLOCKED, (obj,)))
            if obj.type.is_subtype_of(FURNITURE) and obj.type != FLOOR:
                atoms.add(GroundAtom(DUSTY if vec[DUSTY_IDX] > 0.5 else POLISHED, (obj,)))
            if obj.type.is_subtype_of(MOVABLE):
                atoms.update(self._placement_atoms(state, obj, statics))
            elif obj.type != FLOOR:
                atoms.update(
                    GroundAtom(SUPPORTS, (base, obj))
                    for base in statics
                    if base.type.is_subtype_of(FURNITURE)
                    and base.type != FLOOR
                    and base != obj
                    and self.on_top(state, obj, base)
                )
        result = frozenset(atoms)
        state.cache["household_atoms"] = result
        return result

    def _placement_atoms(self, state: State, obj: Object, statics: list[Object]) -> set:
        containers = [
            c for c in statics if c.type.is_subtype_of(CONTAINER) and self.inside(state, obj, c)
        ]
        atoms = {GroundAtom(INSIDE, (obj, c)) for c in containers}
        for target in statics:
            # Something inside a container rests in it, not on what the container stands on
            # (a shoe on a suitcase's thin bottom is not OnTop of the floor), so it is taken
            # out with GraspFromContainer, which needs the container open.
            if target.type.is_subtype_of(FURNITURE) and not containers:
                if self.on_top(state, obj, target):
                    atoms.add(GroundAtom(ON_TOP, (obj, target)))
                if target.type != FLOOR and self.under(state, obj, target):
                    atoms.add(GroundAtom(UNDER, (obj, target)))
            if target.type != FLOOR and self.next_to(state, obj, target):
                atoms.add(GroundAtom(NEXT_TO, (obj, target)))
        return atoms

    # ----- simulation -------------------------------------------------------------------
    def _fail(self, reason: str) -> None:
        """Record why the last step failed (for diagnostics and tests) and fail."""
        self.last_failure = reason

    def step(self, state: State, ground_op: GroundOperator, params: np.ndarray) -> State | None:
        """Run one controller; None when it fails."""
        name = ground_op.controller.name
        objs = ground_op.objects
        params = np.asarray(params, dtype=float)
        if name == NAVIGATE.name:
            result = self._navigate(state, objs[0], params)
        elif name == GRASP.name:
            result = self._grasp(state, objs[0], objs[1], params)
        elif name in PLACE_CONTROLLERS:
            result = self._place(state, name, objs, params)
        elif name in ABSTRACT_CONTROLLERS:
            result = self._abstract_step(state, name, objs)
        else:
            raise ValueError(f"unknown controller {name}")
        key = state.cache.get("household_layout")
        if result is not None and key is not None:
            # Static bodies never move, so the built scene carries over to the next state.
            result.cache["household_layout"] = key
        return result

    def nav_base(self, state: State, obj: Object, params: np.ndarray) -> tuple[float, float, float]:
        """Base pose (x, y, yaw) of NavigateTo(obj): offset from obj, facing it."""
        center = state[obj][POS]
        dx, dy = float(params[0]), float(params[1])
        return float(center[0] + dx), float(center[1] + dy), math.atan2(-dy, -dx)

    def base_in_room(self, state: State, x: float, y: float) -> bool:
        """The base disc lies inside the room's walls."""
        floor = state[self.floor_of(state)]
        local = geo.to_frame(np.array([x, y, 0.0]), floor[POS], yaw_of(floor))
        half = floor[EXTENTS][:2] / 2 - ROBOT_RADIUS
        return bool(np.all(np.abs(local[:2]) <= half))

    def base_collides(self, state: State, x: float, y: float, yaw: float) -> bool:
        """The base at (x, y, yaw) penetrates a body (the hand-crafted rejection test)."""
        world = self.physics
        world.sync(state)
        world.place_robot(x, y, yaw)
        return world.collides(world.robot_body, {world.hand_body})

    def carried_pose(
        self, state: State, obj: Object, x: float, y: float, yaw: float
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

    def _carry_collides(
        self, obj: Object, position: np.ndarray, quat: np.ndarray, hand: np.ndarray
    ) -> bool:
        world = self.physics
        body = world.body_of[obj]
        world.move(obj, position, quat)
        world.set_pose(world.hand_body, hand, np.array([0.0, 0.0, 0.0, 1.0]))
        return world.collides(body, {world.hand_body}) or world.collides(world.hand_body, {body})

    def _navigate(self, state: State, obj: Object, params: np.ndarray) -> State | None:
        x, y, yaw = self.nav_base(state, obj, params)
        if math.hypot(float(params[0]), float(params[1])) < 1e-9:
            return self._fail("navigate: zero offset")
        if not self.base_in_room(state, x, y) or self.base_collides(state, x, y, yaw):
            return self._fail("navigate: base outside the room or colliding")
        robot = state[ROBOT].copy()
        updates: dict[Object, np.ndarray] = {}
        held = self.held_object(state)
        if held is None:
            robot[HAND] = hand_home(x, y)
        else:
            position, quat, hand = self.carried_pose(state, held, x, y, yaw)
            if self._carry_collides(held, position, quat, hand):
                return self._fail("navigate: carried object collides")
            vec = state[held].copy()
            vec[POS], vec[QUAT] = position, quat
            updates[held] = vec
            robot[HAND] = hand
        robot[BASE_X], robot[BASE_X + 1], robot[BASE_YAW] = x, y, yaw
        updates[ROBOT] = robot
        return state.with_updates(updates)

    def grasp_point(self, state: State, obj: Object, params: np.ndarray) -> np.ndarray:
        """World hand position of Grasp(obj) params (offset in the object's yaw frame)."""
        vec = state[obj]
        return geo.from_frame(np.asarray(params[:3], float), vec[POS], yaw_of(vec))

    def approach_paths(
        self, state: State, target: Object, hand: np.ndarray, box: geo.Box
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

    def _approach_clear(
        self, state: State, target: Object, obj: Object, hand: np.ndarray, box: geo.Box
    ) -> bool:
        """Some approach path is free: the hand and `obj` (at `box`) swept along it, and the
        arm segment from the shoulder to its wrist point."""
        world = self.physics
        body = world.body_of[obj]
        robot = state[ROBOT]
        arm_start = shoulder(robot)
        identity = np.array([0.0, 0.0, 0.0, 1.0])
        quat = np.asarray(box.quat if box.quat is not None else geo.yaw_quat(box.yaw))
        ignored = {world.robot_body, world.hand_body, body}
        for path in self.approach_paths(state, target, hand, box):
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

    def _grasp(
        self, state: State, obj: Object, support: Object, params: np.ndarray
    ) -> State | None:
        robot, vec = state[ROBOT], state[obj]
        if robot[HAND_EMPTY] < 0.5 or vec[HELD_IDX] > 0.5:
            return self._fail("grasp: hand not empty")
        hand = self.grasp_point(state, obj, params)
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
        if not self._approach_clear(state, support, obj, hand, box_of(vec)):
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
        position, quat, carried_hand = self.carried_pose(grasped, obj, x, y, yaw)
        if self._carry_collides(obj, position, quat, carried_hand):
            return self._fail("grasp: carry pose collides")
        gripped[POS], gripped[QUAT] = position, quat
        held_robot[HAND] = carried_hand
        return state.with_updates({obj: gripped, ROBOT: held_robot})

    def release_pose(
        self, state: State, obj: Object, target: Object, params: np.ndarray
    ) -> tuple[np.ndarray, float, np.ndarray]:
        """(object centre, object yaw, hand) where Place* params release a held object."""
        tvec, vec, robot = state[target], state[obj], state[ROBOT]
        center = geo.from_frame(np.asarray(params[:3], float), tvec[POS], yaw_of(tvec))
        yaw = yaw_of(vec)
        grip = geo.to_frame(robot[HAND], vec[POS], yaw)
        return center, yaw, geo.from_frame(grip, center, yaw)

    def _place(
        self, state: State, name: str, objs: tuple[Object, ...], params: np.ndarray
    ) -> State | None:
        obj, target = objs[0], objs[1]
        if state[obj][HELD_IDX] < 0.5:
            return self._fail("place: not holding")
        center, yaw, hand = self.release_pose(state, obj, target, params)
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
        if not self._approach_clear(state, approach_target, obj, hand, released):
            return self._fail("place: no free approach")
        # Physics from a clean snapshot: restore, reset every pose, release, settle to rest.
        world.invalidate()
        world.sync(state)
        world.move(obj, center, quat)
        movables = [world.body_of[o] for o in state.objects_of_type(MOVABLE)]
        if not world.settle(self.settle_steps, movables):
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
        if not self._placement_holds(result, name, objs):
            return self._fail("place: relation does not hold")
        return result

    def _placement_holds(self, state: State, name: str, objs: tuple[Object, ...]) -> bool:
        obj, target = objs[0], objs[1]
        if name == PLACE_ON_TOP.name:
            return self.on_top(state, obj, target)
        if name == PLACE_INSIDE.name:
            return self.inside(state, obj, target)
        if name == PLACE_UNDER.name:
            return self.under(state, obj, target)
        return self.next_to(state, obj, target) and self.on_top(state, obj, objs[2])

    def _abstract_step(self, state: State, name: str, objs: tuple[Object, ...]) -> State | None:
        target = objs[0]
        vec = state[target]
        if not self.reachable(state, target):
            return self._fail("abstract: target not reachable")
        robot = state[ROBOT]
        if name == CLEAN.name:
            tool = objs[1]
            if state[tool][HELD_IDX] < 0.5 or vec[DUSTY_IDX] < 0.5:
                return self._fail("clean: no rag or not dusty")
            if not self.pressed_flat(state, tool):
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
        if self._panel_collides(state, target, changed):
            return self._fail("open/close: panel collides")
        return result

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

    @staticmethod
    def pressed_flat(state: State, tool: Object) -> bool:
        """The hand is over the held tool's face, touching its top (a wiping hold)."""
        vec = state[tool]
        local = geo.to_frame(state[ROBOT][HAND], vec[POS], yaw_of(vec))
        half = vec[EXTENTS] / 2
        over = bool(np.all(np.abs(local[:2]) <= half[:2]))
        return over and float(local[2]) - float(half[2]) - HAND_RADIUS <= WIPE_GAP

    def _panel_collides(self, state: State, target: Object, changed: np.ndarray) -> bool:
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

    # ----- learning interface -----------------------------------------------------------
    def payload(self, state: State) -> np.ndarray:
        """The carried object's geometry (10), zeros when the hand is empty."""
        held = self.held_object(state)
        return np.zeros(GEOMETRY_DIM) if held is None else state[held][:GEOMETRY_DIM].copy()

    def features(self, state: State, objects: Sequence[Object]) -> np.ndarray:
        """Robot (7), payload (10), then each operator object's geometry (10 each)."""
        parts = [state[ROBOT], self.payload(state)]
        parts += [state[o][:GEOMETRY_DIM] for o in objects]
        return np.concatenate(parts)

    def feature_names(self, ground_op: GroundOperator) -> tuple[str, ...]:
        """`robot.*`, `payload.*`, then `<role>.*` for the controller's object roles."""
        roles = ROLES[ground_op.controller.name]
        names = [f"robot.{n}" for n in ROBOT_FEATURES]
        names += [f"payload.{n}" for n in GEOMETRY_FEATURES]
        names += [f"{role}.{n}" for role in roles for n in GEOMETRY_FEATURES]
        return tuple(names)

    def aux_signals(
        self, state: State, ground_op: GroundOperator, params: np.ndarray
    ) -> np.ndarray:
        """Intended targets: world frame and the target object's frame (no simulation)."""
        params = ground_op.controller.clip(params)
        name = ground_op.controller.name
        objs = ground_op.objects
        if name == NAVIGATE.name:
            vec = state[objs[0]]
            x, y, yaw = self.nav_base(state, objs[0], params)
            local = geo.to_frame(np.array([x, y, 0.0]), vec[POS], yaw_of(vec))[:2]
            distance = geo.footprint_distance(np.array([x, y]), upright_box(vec))
            relative = geo.wrap_angle(yaw - yaw_of(vec))
            return np.array([x, y, yaw, local[0], local[1], relative, distance])
        if name == GRASP.name:
            vec = state[objs[0]]
            hand = self.grasp_point(state, objs[0], params)
            local = geo.to_frame(hand, vec[POS], yaw_of(vec))
            gap = geo.point_box_distance(hand, upright_box(vec))
            reach = float(np.linalg.norm(hand - shoulder(state[ROBOT])))
            return np.concatenate([hand, local, [gap, reach]])
        if name in PLACE_CONTROLLERS:
            obj, target = objs[0], objs[1]
            if state[obj][HELD_IDX] < 0.5:
                return np.zeros(11)
            center, yaw, hand = self.release_pose(state, obj, target, params)
            tvec = state[target]
            local = geo.to_frame(center, tvec[POS], yaw_of(tvec))
            relative = geo.wrap_angle(yaw - yaw_of(tvec))
            reach = float(np.linalg.norm(hand - shoulder(state[ROBOT])))
            return np.concatenate([center, local, [yaw, relative], hand[:2], [reach]])
        return np.empty(0)

    # ----- hand-crafted sampler ---------------------------------------------------------
    def handcrafted_draw(
        self,
        state: State,
        ground_op: GroundOperator,
        rng: np.random.Generator,
        max_tries: int | None = None,
    ) -> tuple[np.ndarray, int]:
        """The prior work's distributions (issue 10); returns (params, tries <= max_tries)."""
        name = ground_op.controller.name
        objs = ground_op.objects
        if name == NAVIGATE.name:
            limit = NAV_TRIES if max_tries is None else max(1, min(NAV_TRIES, max_tries))
            return self._draw_navigate(state, objs[0], rng, limit)
        if name == GRASP.name:
            low, high = GRASP.low_array, GRASP.high_array
            return rng.uniform(low, high), 1
        if name in PLACE_CONTROLLERS:
            return self._draw_place(state, name, objs, rng), 1
        return np.empty(0), 1

    def _draw_navigate(
        self, state: State, obj: Object, rng: np.random.Generator, limit: int
    ) -> tuple[np.ndarray, int]:
        center = state[obj][POS]
        params = np.zeros(2)
        for tries in range(1, limit + 1):
            distance = rng.uniform(*NAV_DISTANCE)
            angle = rng.uniform(-math.pi, math.pi)
            params = np.array([distance * math.cos(angle), distance * math.sin(angle)])
            x, y = float(center[0] + params[0]), float(center[1] + params[1])
            if not self.base_collides(state, x, y, math.atan2(-params[1], -params[0])):
                return params, tries
        return params, limit

    def place_faces(self, state: State, name: str, objs: tuple[Object, ...]) -> list[geo.Face]:
        """The faces a hand-crafted Place* draws from, in the target's frame."""
        target = objs[1]
        tvec = state[target]
        spec = spec_of(target)
        levels = bodies.levels_of(spec.kind, tvec[EXTENTS], spec.levels)
        if name == PLACE_ON_TOP.name:
            return bodies.support_faces(spec.kind, tvec[EXTENTS], levels)
        if name == PLACE_INSIDE.name:
            return bodies.inside_faces(spec.kind, tvec[EXTENTS], levels)
        if name == PLACE_UNDER.name:
            half = tvec[EXTENTS] / 2
            return [geo.Face(-float(half[2]), (0.0, 0.0), (float(half[0]), float(half[1])))]
        # NextTo: the surface's top face, expressed in the target's frame.
        surface = objs[2]
        svec = state[surface]
        sspec = spec_of(surface)
        slevels = bodies.levels_of(sspec.kind, svec[EXTENTS], sspec.levels)
        top = bodies.support_faces(sspec.kind, svec[EXTENTS], slevels)[-1]
        center = geo.from_frame(np.array([*top.center_xy, top.z]), svec[POS], yaw_of(svec))
        local = geo.to_frame(center, tvec[POS], yaw_of(tvec))
        # Surface and target are aligned in every scene (a sink on its counter).
        return [geo.Face(float(local[2]), (float(local[0]), float(local[1])), top.half_xy)]

    def _draw_place(
        self, state: State, name: str, objs: tuple[Object, ...], rng: np.random.Generator
    ) -> np.ndarray:
        faces = self.place_faces(state, name, objs)
        if not faces:
            return np.zeros(3)
        face = faces[int(rng.integers(len(faces)))]
        xy = np.asarray(face.center_xy) + rng.uniform(-1.0, 1.0, size=2) * np.asarray(face.half_xy)
        half_height = float(state[objs[0]][EXTENTS][2]) / 2
        return np.array([xy[0], xy[1], face.z + half_height + DROP_HEIGHT])

    # ----- problems ---------------------------------------------------------------------
    def sample_task(self, rng: np.random.Generator) -> Task:
        """Retry the family's generator until it produces a valid layout."""
        for _ in range(1000):
            task = self.generate(rng)
            if task is not None:
                return task
        raise RuntimeError(f"{self.name}: could not generate a problem in 1000 tries")

    def generate(self, rng: np.random.Generator) -> Task | None:
        """One attempt at a problem; None if the random layout was infeasible."""
        raise NotImplementedError

    # ----- rendering --------------------------------------------------------------------
    def render(
        self, state: State, path: str | Path, plan: Sequence[PlanStep] | None = None
    ) -> None:
        """PNG of a state (or a plan: base poses along it over the final state)."""
        from tamp_ll.domains.household.render import render_household

        render_household(self, state, Path(path), plan)

"""The planar world: types, controllers, collision queries and the shared pick-and-place model.

Every planar domain subclasses `PlanarDomain` and only supplies its types, a problem
generator and, where it differs, the rules of `contains`, `pick_allowed` and
`nav_reference`, the generator's `approach_zone` and the drawing hooks `outline` and
`draw_extras`. The controllers and operators are the same for all of them, so a generic
sampler per controller is meaningful across domains.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pymunk

from tamp_ll.core.interfaces import DEFAULT_FEATURE_GROUP, Domain, PlanStep
from tamp_ll.core.structs import (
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
from tamp_ll.domains.planar import aux
from tamp_ll.domains.planar import geometry as geo
from tamp_ll.domains.planar.features import FeatureSpec, feature_set
from tamp_ll.domains.planar.types import (  # noqa: F401 - the planar vocabulary, re-exported
    CONTAINER,
    ENTITY,
    EXTENSION_IDX,
    HAND_EMPTY_IDX,
    HELD,
    MOVABLE,
    NAV_MARGIN,
    NAVIGATE,
    OBSTACLE,
    PAYLOAD_DIM,
    PAYLOAD_NAMES,
    PICK,
    PLACE,
    RECT_FEATURES,
    ROBOT,
    ROBOT_FEATURES,
    ROBOT_TYPE,
    YAW,
    L,
    W,
    X,
    Y,
    corners_of,
    rect_pose,
)

HAND_EMPTY = Predicate("HandEmpty", ())
HOLDING = Predicate("Holding", (MOVABLE,))
REACHABLE = Predicate("Reachable", (ENTITY,))
IN = Predicate("In", (MOVABLE, CONTAINER))
ON_FLOOR = Predicate("OnFloor", (MOVABLE,))
# The robot can always drive, so the abstraction always reports CanNavigate; NavigateTo
# deletes it and Pick / Place restore it, which stops the task planner from chaining
# moves (two moves in a row are one move) and keeps Navigate/Pick/Navigate/Place per object.
CAN_NAVIGATE = Predicate("CanNavigate", ())


def _operators() -> tuple[Operator, ...]:
    o, c, target = Variable("o", MOVABLE), Variable("c", CONTAINER), Variable("target", ENTITY)
    return (
        Operator(
            "NavigateTo",
            (target,),
            frozenset({LiftedAtom(CAN_NAVIGATE, ())}),
            frozenset({LiftedAtom(REACHABLE, (target,))}),
            frozenset({LiftedAtom(CAN_NAVIGATE, ())}),
            NAVIGATE,
        ),
        Operator(
            "Pick",
            (o,),
            frozenset(
                {
                    LiftedAtom(HAND_EMPTY, ()),
                    LiftedAtom(REACHABLE, (o,)),
                    LiftedAtom(ON_FLOOR, (o,)),
                }
            ),
            frozenset({LiftedAtom(HOLDING, (o,)), LiftedAtom(CAN_NAVIGATE, ())}),
            # Consuming Reachable forces a fresh NavigateTo before each Pick / Place.
            frozenset(
                {
                    LiftedAtom(HAND_EMPTY, ()),
                    LiftedAtom(REACHABLE, (o,)),
                    LiftedAtom(ON_FLOOR, (o,)),
                }
            ),
            PICK,
        ),
        Operator(
            "Place",
            (o, c),
            frozenset({LiftedAtom(HOLDING, (o,)), LiftedAtom(REACHABLE, (c,))}),
            frozenset(
                {LiftedAtom(IN, (o, c)), LiftedAtom(HAND_EMPTY, ()), LiftedAtom(CAN_NAVIGATE, ())}
            ),
            frozenset({LiftedAtom(HOLDING, (o,)), LiftedAtom(REACHABLE, (c,))}),
            PLACE,
        ),
    )


OPERATORS = _operators()

# Collision categories: the robot disc hits everything; carried objects and the gripper
# pass over containers but not over other objects.
CAT_OBJECT = 0b01
CAT_CONTAINER = 0b10
COLLISION_TOL = 1e-6
# `against_wall` leaves this hair of a gap so rounding never puts a corner outside the room.
WALL_FLUSH_GAP = 1e-9
SCATTER_TRIES = 50  # layouts tried per object when its approach zone is blocked
TASK_GENERATION_TRIES = 200  # random layouts tried per problem before giving up
MAX_CLUTTER_FRACTION = 0.25  # obstacles may cover at most this share of the room
# Random sequential placement of rectangles jams near 55% coverage: fewer objects than this
# (each with its gap) never fit, and trying would take minutes (domain.num_objects=[1000,1000]).
RANDOM_PACKING_FRACTION = 0.55
NO_CLUTTER_SIZE = (1.0, 1.0)  # obstacle size of domains without a clutter option


class CollisionWorld:
    """pymunk space of a state's resting entities, for shape and segment queries."""

    def __init__(self, state: State) -> None:
        self.space = pymunk.Space()
        self.shape_owner: dict[pymunk.Shape, Object] = {}
        self.groups: dict[Object, int] = {}
        for index, obj in enumerate(state.objects_of_type(ENTITY)):
            vec = state[obj]
            if vec[HELD] > 0.5:  # carried objects move with the robot; queried separately
                continue
            shape = pymunk.Poly(self.space.static_body, corners_of(vec).tolist())
            category = CAT_CONTAINER if obj.type.is_subtype_of(CONTAINER) else CAT_OBJECT
            shape.filter = pymunk.ShapeFilter(group=index + 1, categories=category)
            self.space.add(shape)
            self.shape_owner[shape] = obj
            self.groups[obj] = index + 1
        self._body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self._disc = pymunk.Circle(self._body, geo.ROBOT_RADIUS)

    @staticmethod
    def of(state: State) -> CollisionWorld:
        """The (cached) collision world of a state."""
        world = state.cache.get("collision_world")
        if world is None:
            world = state.cache["collision_world"] = CollisionWorld(state)
        return world

    def _filter(self, ignore: Object | None, mask: int) -> pymunk.ShapeFilter:
        return pymunk.ShapeFilter(group=self.groups.get(ignore, 0), mask=mask)

    def _penetrates(self, shape: pymunk.Shape) -> bool:
        for info in self.space.shape_query(shape):
            points = info.contact_point_set.points
            if not points or min(p.distance for p in points) < -COLLISION_TOL:
                return True
        return False

    def disc_collides(self, center: np.ndarray, ignore: Object | None = None) -> bool:
        """Robot disc at `center` overlaps any resting entity."""
        self._body.position = (float(center[0]), float(center[1]))
        self._disc.filter = self._filter(ignore, CAT_OBJECT | CAT_CONTAINER)
        return self._penetrates(self._disc)

    def polygon_collides(self, corners: np.ndarray, ignore: Object | None = None) -> bool:
        """A carried polygon overlaps a resting object (containers excluded)."""
        self._body.position = (0.0, 0.0)
        poly = pymunk.Poly(self._body, corners.tolist())
        poly.filter = self._filter(ignore, CAT_OBJECT)
        return self._penetrates(poly)

    def segment_collides(self, a: np.ndarray, b: np.ndarray, ignore: Object | None = None) -> bool:
        """The gripper segment ab meets a resting object (containers excluded)."""
        hits = self.space.segment_query(
            (float(a[0]), float(a[1])),
            (float(b[0]), float(b[1])),
            0.0,
            self._filter(ignore, CAT_OBJECT),
        )
        return bool(hits)

    def segment_hits(self, a: np.ndarray, b: np.ndarray) -> list[Object]:
        """Every resting entity the segment ab meets."""
        hits = self.space.segment_query(
            (float(a[0]), float(a[1])), (float(b[0]), float(b[1])), 0.0, pymunk.ShapeFilter()
        )
        return sorted({self.shape_owner[h.shape] for h in hits})


@dataclass(frozen=True)
class Range:
    """A closed interval to draw sizes from."""

    low: float
    high: float

    def sample(self, rng: np.random.Generator) -> float:
        """Uniform draw."""
        return float(rng.uniform(self.low, self.high))


def _is_int(value: object) -> bool:
    return isinstance(value, int | np.integer) and not isinstance(value, bool)


def as_count(value: object, name: str, minimum: int = 0) -> int:
    """An integer setting from a config (no silent rounding of 4.7 or true)."""
    if not _is_int(value) or int(value) < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def as_count_range(value: Sequence[int], name: str = "num_objects") -> tuple[int, int]:
    """Accept [low, high] object counts from configs (both inclusive, integers)."""
    values = list(value)
    if len(values) != 2 or not all(_is_int(v) for v in values):
        raise ValueError(f"{name} must be two integers [low, high], got {values}")
    low, high = (int(v) for v in values)
    if not 1 <= low <= high:
        raise ValueError(f"{name}: object count range [{low}, {high}] needs 1 <= low <= high")
    return low, high


def as_size(value: object, name: str) -> float:
    """A positive finite length from a config."""
    if isinstance(value, bool) or not isinstance(value, int | float | np.floating):
        raise ValueError(f"{name} must be a number, got {value!r}")
    value = float(value)
    if not math.isfinite(value) or value < 0:
        raise ValueError(f"{name} must be a finite number >= 0, got {value}")
    return value


def sample_count(rng: np.random.Generator, counts: tuple[int, int]) -> int:
    """Uniform integer in an inclusive count range."""
    return int(rng.integers(counts[0], counts[1] + 1))


def as_range(value: Sequence[float] | Range, name: str = "range", positive: bool = True) -> Range:
    """Accept [low, high] lists of finite numbers from configs (sizes: both positive)."""
    if isinstance(value, Range):
        return value
    values = list(value)
    if len(values) != 2 or any(
        isinstance(v, bool) or not isinstance(v, int | float) for v in values
    ):
        raise ValueError(f"{name} must be two numbers [low, high], got {values}")
    low, high = (float(v) for v in values)
    if not (math.isfinite(low) and math.isfinite(high)):
        raise ValueError(f"{name} must be finite, got [{low}, {high}]")
    if low > high:
        raise ValueError(f"{name}: range [{low}, {high}] is empty")
    if positive and low <= 0:
        raise ValueError(f"{name} must be positive, got [{low}, {high}]")
    return Range(low, high)


class PlanarDomain(Domain):
    """Shared mechanics of the pymunk 2D pick-and-place domains."""

    name = "planar"
    object_types: tuple[Type, ...] = ()
    container_types: tuple[Type, ...] = ()

    def __init__(
        self,
        num_obstacles: int = 0,
        obstacle_size: Sequence[float] = NO_CLUTTER_SIZE,
        features: FeatureSpec = DEFAULT_FEATURE_GROUP,
    ) -> None:
        """Clutter (obstacles not in the goal) is an option of the pick-and-place domains;
        `features` names the feature set (the `features` config group)."""
        self.feature_set = feature_set(features)
        self.feature_group = self.feature_set.group
        self.num_obstacles = as_count(num_obstacles, "num_obstacles")
        self.obstacle_size = as_range(obstacle_size, "obstacle_size")
        most = int(MAX_CLUTTER_FRACTION * geo.ROOM_SIZE**2 / self.obstacle_size.high**2)
        if self.num_obstacles > most:
            raise ValueError(
                f"num_obstacles={self.num_obstacles}: obstacles of up to "
                f"{self.obstacle_size.high:g} x {self.obstacle_size.high:g} would cover more "
                f"than {MAX_CLUTTER_FRACTION:.0%} of the room; at most {most} fit"
            )

    # ----- symbolic model -------------------------------------------------------------
    @property
    def types(self) -> tuple[Type, ...]:
        """Robot, abstract entity types and this domain's concrete types."""
        base = (ROBOT_TYPE, ENTITY, MOVABLE, CONTAINER, OBSTACLE)
        return base + self.object_types + self.container_types

    @property
    def predicates(self) -> tuple[Predicate, ...]:
        """The planar predicates."""
        return (HAND_EMPTY, HOLDING, REACHABLE, IN, ON_FLOOR, CAN_NAVIGATE)

    @property
    def operators(self) -> tuple[Operator, ...]:
        """NavigateTo / Pick / Place."""
        return OPERATORS

    # ----- domain rules (overridden per domain) ---------------------------------------
    def contains(self, state: State, obj: Object, container: Object) -> bool:
        """In(obj, container): by default the whole object lies inside the container."""
        return geo.rect_inside_rect(corners_of(state[obj]), *rect_pose(state[container]))

    def pick_allowed(self, state: State, obj: Object, tip_local: np.ndarray, theta: float) -> bool:
        """Extra grasp rule (tip in the object's frame, holding angle); none by default."""
        return True

    def nav_reference(self, state: State, obj: Object, target_local: np.ndarray) -> np.ndarray:
        """Point of `obj` (in its frame) that NavigateTo's aux distance refers to."""
        vec = state[obj]
        return geo.nearest_point_on_rect(target_local, float(vec[W]), float(vec[L]))

    def approach_zone(self, type_: Type, vec: np.ndarray) -> np.ndarray | None:
        """Floor polygon a generator keeps free so the object can be grasped; none by default."""
        return None

    def place_regions(
        self, state: State, container: Object
    ) -> list[tuple[np.ndarray, float, float]]:
        """(centre in the container's frame, w, l) of where `In` wants objects; its interior."""
        vec = state[container]
        return [(np.zeros(2), float(vec[W]), float(vec[L]))]

    def outline(self, state: State, obj: Object) -> np.ndarray:
        """Polygon drawn for an entity (world frame); its rectangle by default."""
        return corners_of(state[obj])

    # ----- simulation -----------------------------------------------------------------
    def step(self, state: State, ground_op: GroundOperator, params: np.ndarray) -> State | None:
        """Execute NavigateTo / Pick / Place; None on collision or unmet controller rule."""
        name = ground_op.controller.name
        if name == NAVIGATE.name:
            return self._navigate(state, ground_op.objects[0], params)
        if name == PICK.name:
            return self._pick(state, ground_op.objects[0], params)
        if name == PLACE.name:
            return self._place(state, ground_op.objects[0], ground_op.objects[1], params)
        raise ValueError(f"unknown controller {name}")

    @staticmethod
    def held_object(state: State) -> Object | None:
        """The carried object, if any."""
        for obj in state.objects_of_type(MOVABLE):
            if state[obj][HELD] > 0.5:
                return obj
        return None

    @staticmethod
    def nav_target(state: State, obj: Object, params: np.ndarray) -> np.ndarray:
        """World position of the NavigateTo target."""
        x, y, w, l, yaw = rect_pose(state[obj])
        local = np.array([params[0] * (w / 2 + NAV_MARGIN), params[1] * (l / 2 + NAV_MARGIN)])
        return geo.from_frame(local, np.array([x, y]), yaw)

    def _navigate(self, state: State, obj: Object, params: np.ndarray) -> State | None:
        robot = state[ROBOT]
        target = self.nav_target(state, obj, params)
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
        held = self.held_object(state)
        if held is not None:
            moved = self._carry(state[held], robot, new_robot)
            corners = corners_of(moved)
            if not geo.polygon_in_room(corners) or world.polygon_collides(corners):
                return None
            tip = geo.gripper_tip(target[0], target[1], yaw, float(robot[EXTENSION_IDX]))
            if world.segment_collides(geo.gripper_base(target[0], target[1], yaw), tip):
                return None
            updates[held] = moved
        return state.with_updates(updates)

    @staticmethod
    def _carry(vec: np.ndarray, old_robot: np.ndarray, new_robot: np.ndarray) -> np.ndarray:
        """Move a carried rectangle rigidly with the robot base."""
        local = geo.to_frame(vec[:2], old_robot[:2], float(old_robot[2]))
        moved = vec.copy()
        moved[:2] = geo.from_frame(local, new_robot[:2], float(new_robot[2]))
        moved[YAW] = geo.wrap_angle(float(vec[YAW] - old_robot[2] + new_robot[2]))
        return moved

    def _pick(self, state: State, obj: Object, params: np.ndarray) -> State | None:
        robot = state[ROBOT]
        if robot[HAND_EMPTY_IDX] < 0.5 or state[obj][HELD] > 0.5:
            return None
        extension, theta = float(params[0]), float(params[1])
        rx, ry, ryaw = float(robot[0]), float(robot[1]), float(robot[2])
        tip = geo.gripper_tip(rx, ry, ryaw, extension)
        x, y, w, l, yaw = rect_pose(state[obj])
        if not geo.point_in_rect(tip, x, y, w, l, yaw):
            return None
        if not self.pick_allowed(state, obj, geo.to_frame(tip, np.array([x, y]), yaw), theta):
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

    @staticmethod
    def place_pose(state: State, obj: Object, extension: float) -> np.ndarray:
        """Feature vector of the carried object after moving the gripper to `extension`."""
        robot = state[ROBOT]
        shift = geo.GRIPPER_MAX_LENGTH * (extension - float(robot[EXTENSION_IDX]))
        moved = state[obj].copy()
        moved[:2] = moved[:2] + shift * geo.heading(float(robot[2]))
        return moved

    def _place(
        self, state: State, obj: Object, container: Object, params: np.ndarray
    ) -> State | None:
        robot = state[ROBOT]
        if state[obj][HELD] < 0.5:
            return None
        extension = float(params[0])
        moved = self.place_pose(state, obj, extension)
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
        if not self.contains(next_state, obj, container):
            return None
        return next_state

    # ----- abstraction ----------------------------------------------------------------
    def abstract(self, state: State) -> frozenset[GroundAtom]:
        """HandEmpty, Holding, Reachable (the fully extended gripper meets it), In, OnFloor."""
        robot = state[ROBOT]
        atoms: set[GroundAtom] = {GroundAtom(CAN_NAVIGATE, ())}
        if robot[HAND_EMPTY_IDX] > 0.5:
            atoms.add(GroundAtom(HAND_EMPTY, ()))
        rx, ry, ryaw = float(robot[0]), float(robot[1]), float(robot[2])
        world = CollisionWorld.of(state)
        reach = world.segment_hits(
            geo.gripper_base(rx, ry, ryaw), geo.gripper_tip(rx, ry, ryaw, 1.0)
        )
        atoms.update(GroundAtom(REACHABLE, (o,)) for o in reach)
        containers = state.objects_of_type(CONTAINER)
        for obj in state.objects_of_type(MOVABLE):
            if state[obj][HELD] > 0.5:
                atoms.add(GroundAtom(HOLDING, (obj,)))
                continue
            inside = [c for c in containers if self.contains(state, obj, c)]
            atoms.update(GroundAtom(IN, (obj, c)) for c in inside)
            if not inside:
                atoms.add(GroundAtom(ON_FLOOR, (obj,)))
        return frozenset(atoms)

    # ----- learning interface ---------------------------------------------------------
    def feature_names(self, ground_op: GroundOperator) -> tuple[str, ...]:
        """The composed feature set's names for this operator (features.py)."""
        return self.feature_set.names(ground_op)

    def features(self, state: State, objects: Sequence[Object]) -> np.ndarray:
        """The composed feature set's features of the operator objects (features.py)."""
        return self.feature_set.compute(self, state, objects)

    def aux_signals(
        self, state: State, ground_op: GroundOperator, params: np.ndarray
    ) -> np.ndarray:
        """Intended geometric effects (7 for NavigateTo, 4 for Pick and Place; aux.py)."""
        return aux.aux_signals(self, state, ground_op, params)

    def aux_signals_batch(
        self, state: State, ground_op: GroundOperator, params: np.ndarray
    ) -> np.ndarray:
        """`aux_signals` of many params at once, in one NumPy pass (aux.py)."""
        batch = aux.aux_signals_batch(self, state, ground_op, params)
        return super().aux_signals_batch(state, ground_op, params) if batch is None else batch

    def aux_distance(self, state: State, ground_op: GroundOperator, params: np.ndarray) -> float:
        """One geometric label: how far the intended point is from its reference (aux.py)."""
        return aux.aux_distance(self, state, ground_op, params)

    def sample_task(self, rng: np.random.Generator) -> Task:
        """Retry the domain's generator until it produces a valid layout (bounded)."""
        for _ in range(TASK_GENERATION_TRIES):
            task = self.generate(rng)
            if task is not None:
                return task
        raise RuntimeError(
            f"{self.name}: no valid layout in {TASK_GENERATION_TRIES} tries; the sizes, "
            "counts or clutter do not fit in the room"
        )

    def generate(self, rng: np.random.Generator) -> Task | None:
        """One attempt at a problem; None if the random layout was infeasible."""
        raise NotImplementedError

    @staticmethod
    def rect(x: float, y: float, w: float, l: float, yaw: float) -> np.ndarray:
        """Feature vector of a resting rectangle."""
        return np.array([x, y, w, l, geo.wrap_angle(yaw), 0.0])

    @staticmethod
    def place_rect(
        rng: np.random.Generator,
        w: float,
        l: float,
        occupied: list[np.ndarray],
        yaw: float | None = None,
        gap: float = 0.0,
        tries: int = 200,
        wall_gap: float = 0.0,
    ) -> np.ndarray | None:
        """A random pose in the room that overlaps none of the `occupied` polygons.

        `gap` is the clearance kept from `occupied`, `wall_gap` the clearance from the walls.
        """
        for _ in range(tries):
            angle = float(rng.uniform(-math.pi, math.pi)) if yaw is None else yaw
            x, y = rng.uniform(0.0, geo.ROOM_SIZE, size=2)
            vec = PlanarDomain.rect(float(x), float(y), w, l, angle)
            corners = corners_of(vec)
            if np.any(corners < wall_gap) or np.any(corners > geo.ROOM_SIZE - wall_gap):
                continue
            if any(geo.polygons_overlap(corners, other, gap) for other in occupied):
                continue
            return vec
        return None

    def scatter_movables(
        self,
        rng: np.random.Generator,
        type_: Type,
        count: int,
        width: Range,
        length: Range | None,
        occupied: list[np.ndarray],
        gap: float,
    ) -> dict[Object, np.ndarray] | None:
        """`count` objects named `<type><i>` on the free floor; `length=None` makes squares.

        Each object's `approach_zone` (if any) must lie in the room and stay clear too; the
        object's corners and its zone are appended to `occupied`.
        """
        result = {}
        for i in range(count):
            w = width.sample(rng)
            l = w if length is None else length.sample(rng)
            for _ in range(SCATTER_TRIES):
                vec = self.place_rect(rng, w, l, occupied, gap=gap)
                if vec is None:
                    return None
                zone = self.approach_zone(type_, vec)
                if zone is None:
                    break
                if geo.polygon_in_room(zone) and not any(
                    geo.polygons_overlap(zone, other) for other in occupied
                ):
                    occupied.append(zone)
                    break
            else:
                return None
            result[Object(f"{type_.name}{i}", type_)] = vec
            occupied.append(corners_of(vec))
        return result

    @staticmethod
    def against_wall(rng: np.random.Generator, w: float, l: float) -> np.ndarray:
        """A rectangle flush with a random wall, its length along the wall, local -x facing it."""
        yaw = float(rng.integers(4)) * math.pi / 2
        half_room = geo.ROOM_SIZE / 2
        offset = float(rng.uniform(-(half_room - l / 2), half_room - l / 2))
        local = np.array([-(half_room - w / 2 - WALL_FLUSH_GAP), offset])
        center = np.full(2, half_room) + geo.rotation(yaw) @ local
        return PlanarDomain.rect(float(center[0]), float(center[1]), w, l, yaw)

    def scatter_obstacles(
        self, rng: np.random.Generator, occupied: list[np.ndarray]
    ) -> dict[Object, np.ndarray] | None:
        """Clutter: obstacles that are not part of the goal."""
        result = {}
        for i in range(self.num_obstacles):
            size = self.obstacle_size
            vec = self.place_rect(rng, size.sample(rng), size.sample(rng), occupied, gap=0.2)
            if vec is None:
                return None
            result[Object(f"obstacle{i}", OBSTACLE)] = vec
            occupied.append(corners_of(vec))
        return result

    @staticmethod
    def place_robot(
        rng: np.random.Generator, entities: dict[Object, np.ndarray], tries: int = 500
    ) -> np.ndarray | None:
        """A collision-free robot pose from which nothing is reachable yet."""
        for _ in range(tries):
            x, y = rng.uniform(geo.ROBOT_RADIUS, geo.ROOM_SIZE - geo.ROBOT_RADIUS, size=2)
            yaw = float(rng.uniform(-math.pi, math.pi))
            center = np.array([x, y])
            if any(
                geo.disc_hits_rect(center, geo.ROBOT_RADIUS, *rect_pose(v))
                for v in entities.values()
            ):
                continue
            base, tip = geo.gripper_base(x, y, yaw), geo.gripper_tip(x, y, yaw, 1.0)
            if any(geo.segment_hits_rect(base, tip, *rect_pose(v)) for v in entities.values()):
                continue
            return np.array([x, y, yaw, 1.0, 0.0])
        return None

    def finish_task(
        self,
        rng: np.random.Generator,
        movables: dict[Object, np.ndarray],
        containers: dict[Object, np.ndarray],
        goal_container: Object,
        occupied: list[np.ndarray] | None = None,
    ) -> Task | None:
        """Add clutter and the robot, and set the goal: every movable In the container.

        `occupied` (default: the movables' and containers' corners) is what clutter avoids.
        """
        if occupied is None:
            occupied = [corners_of(v) for v in (*movables.values(), *containers.values())]
        obstacles = self.scatter_obstacles(rng, occupied)
        if obstacles is None:
            return None
        entities = {**movables, **containers, **obstacles}
        robot = self.place_robot(rng, entities)
        if robot is None:
            return None
        state = State({ROBOT: robot, **entities})
        goal = frozenset(GroundAtom(IN, (o, goal_container)) for o in movables)
        return Task(state, goal, self.name)

    # ----- rendering ------------------------------------------------------------------
    def render(
        self, state: State, path: str | Path, plan: Sequence[PlanStep] | None = None
    ) -> None:
        """PNG of a state, or of a plan (robot poses along it, objects' final poses)."""
        from tamp_ll.domains.planar.render import render_planar

        render_planar(self, state, Path(path), plan)

    def draw_extras(self, ax, state: State) -> None:  # matplotlib axes
        """Domain-specific marks (handles, pockets); nothing by default."""


class ContainerDomain(PlanarDomain):
    """Objects scattered on the floor, one container, goal: every object In the container.

    Subclasses give `object_type` / `container_type` and their default sizes; where their
    rules differ they override the hooks above (and `place_container`).
    """

    object_type: Type
    container_type: Type

    def __init__(
        self,
        num_objects: Sequence[int],
        object_width: Sequence[float],
        object_length: Sequence[float] | None,
        container_width: Sequence[float],
        container_length: Sequence[float] | None,
        object_gap: float,
        container_wall_gap: float,
        num_obstacles: int,
        obstacle_size: Sequence[float],
        features: FeatureSpec = DEFAULT_FEATURE_GROUP,
    ) -> None:
        """A `None` length makes squares (the width is then the side)."""
        super().__init__(num_obstacles, obstacle_size, features)
        self.object_types = (self.object_type,)
        self.container_types = (self.container_type,)
        self.num_objects = as_count_range(num_objects)
        self.object_width = as_range(object_width, "object_width")
        self.object_length = (
            None if object_length is None else as_range(object_length, "object_length")
        )
        self.container_width = as_range(container_width, "container_width")
        self.container_length = (
            None if container_length is None else as_range(container_length, "container_length")
        )
        self.object_gap = as_size(object_gap, "object_gap")
        self.container_wall_gap = as_size(container_wall_gap, "container_wall_gap")
        self.check_objects_fit()

    def check_objects_fit(self) -> None:
        """Refuse counts whose smallest objects could not be placed at random in the room."""
        low = self.object_width.low
        length = low if self.object_length is None else self.object_length.low
        footprint = (low + self.object_gap) * (length + self.object_gap)
        most = int(RANDOM_PACKING_FRACTION * geo.ROOM_SIZE**2 / footprint)
        if self.num_objects[0] > most:
            raise ValueError(
                f"num_objects={list(self.num_objects)}: objects of at least {low:g} x "
                f"{length:g} with gap {self.object_gap:g} do not fit in the room; at most "
                f"{most} do"
            )

    def sample_container_size(self, rng: np.random.Generator) -> tuple[float, float]:
        """(w, l) of a new container."""
        w = self.container_width.sample(rng)
        return w, (w if self.container_length is None else self.container_length.sample(rng))

    def place_container(self, rng: np.random.Generator) -> np.ndarray | None:
        """The container's pose: anywhere, at least `container_wall_gap` from the walls."""
        w, l = self.sample_container_size(rng)
        return self.place_rect(rng, w, l, [], wall_gap=self.container_wall_gap)

    def generate(self, rng: np.random.Generator) -> Task | None:
        """Container first, then the objects on the free floor, then clutter and the robot."""
        container_vec = self.place_container(rng)
        if container_vec is None:
            return None
        count = sample_count(rng, self.num_objects)
        occupied = [corners_of(container_vec)]
        movables = self.scatter_movables(
            rng,
            self.object_type,
            count,
            self.object_width,
            self.object_length,
            occupied,
            self.object_gap,
        )
        if movables is None:
            return None
        container = Object(self.container_type.name, self.container_type)
        return self.finish_task(rng, movables, {container: container_vec}, container, occupied)

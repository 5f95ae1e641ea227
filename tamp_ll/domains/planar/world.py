"""The planar world: the shared pick-and-place model of the pymunk 2D domains, composed.

Every planar domain subclasses `PlanarDomain` and only supplies its types, a problem
generator and, where it differs, the rules of `contains`, `pick_allowed` and
`nav_reference`, the generator's `approach_zone` and the drawing hooks `outline` and
`draw_extras`. The controllers and operators are the same for all of them, so a generic
sampler per controller is meaningful across domains. Each part lives in its own module:
types.py (the vocabulary), symbolic.py (predicates, operators, abstract()), collision.py
(the pymunk collision world), controllers.py (NavigateTo / Pick / Place), validators.py
(config checks), tasks.py (task generation), features.py, aux.py and render.py.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from tamp_ll.core.interfaces import DEFAULT_FEATURE_GROUP, Domain, PlanStep
from tamp_ll.core.structs import (
    GroundAtom,
    GroundOperator,
    Object,
    Operator,
    Predicate,
    State,
    Task,
    Type,
)
from tamp_ll.domains.planar import aux, controllers, symbolic, tasks
from tamp_ll.domains.planar import geometry as geo
from tamp_ll.domains.planar.collision import (
    CAT_CONTAINER,
    CAT_OBJECT,
    COLLISION_TOL,
    CollisionWorld,
)
from tamp_ll.domains.planar.features import FeatureSpec, feature_set
from tamp_ll.domains.planar.symbolic import (
    CAN_NAVIGATE,
    HAND_EMPTY,
    HOLDING,
    IN,
    ON_FLOOR,
    OPERATORS,
    PREDICATES,
    REACHABLE,
)
from tamp_ll.domains.planar.tasks import (
    MAX_CLUTTER_FRACTION,
    NO_CLUTTER_SIZE,
    RANDOM_PACKING_FRACTION,
    SCATTER_TRIES,
    TASK_GENERATION_TRIES,
    WALL_FLUSH_GAP,
    sample_count,
)
from tamp_ll.domains.planar.types import (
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
from tamp_ll.domains.planar.validators import (
    Range,
    as_count,
    as_count_range,
    as_range,
    as_size,
)

# Re-exported: the planar domains and tests import the vocabulary from here (each name is
# defined once, in the module named above).
__all__ = [
    "CAN_NAVIGATE",
    "CAT_CONTAINER",
    "CAT_OBJECT",
    "COLLISION_TOL",
    "CONTAINER",
    "ENTITY",
    "EXTENSION_IDX",
    "HAND_EMPTY",
    "HAND_EMPTY_IDX",
    "HELD",
    "HOLDING",
    "IN",
    "MAX_CLUTTER_FRACTION",
    "MOVABLE",
    "NAVIGATE",
    "NAV_MARGIN",
    "NO_CLUTTER_SIZE",
    "OBSTACLE",
    "ON_FLOOR",
    "OPERATORS",
    "PAYLOAD_DIM",
    "PAYLOAD_NAMES",
    "PICK",
    "PLACE",
    "RANDOM_PACKING_FRACTION",
    "REACHABLE",
    "RECT_FEATURES",
    "ROBOT",
    "ROBOT_FEATURES",
    "ROBOT_TYPE",
    "SCATTER_TRIES",
    "TASK_GENERATION_TRIES",
    "WALL_FLUSH_GAP",
    "YAW",
    "CollisionWorld",
    "ContainerDomain",
    "L",
    "PlanarDomain",
    "Range",
    "W",
    "X",
    "Y",
    "as_count",
    "as_count_range",
    "as_range",
    "as_size",
    "corners_of",
    "rect_pose",
    "sample_count",
]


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
        return PREDICATES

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

    # ----- simulation (controllers.py) ------------------------------------------------
    def step(self, state: State, ground_op: GroundOperator, params: np.ndarray) -> State | None:
        """Execute NavigateTo / Pick / Place; None on collision or unmet controller rule."""
        return controllers.step(self, state, ground_op, params)

    held_object = staticmethod(controllers.held_object)
    nav_target = staticmethod(controllers.nav_target)
    place_pose = staticmethod(controllers.place_pose)

    # ----- abstraction (symbolic.py) --------------------------------------------------
    def abstract(self, state: State) -> frozenset[GroundAtom]:
        """HandEmpty, Holding, Reachable (the fully extended gripper meets it), In, OnFloor."""
        return symbolic.abstract(self, state)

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

    # ----- task generation (tasks.py) -------------------------------------------------
    def sample_task(self, rng: np.random.Generator) -> Task:
        """Retry the domain's generator until it produces a valid layout (bounded)."""
        return tasks.sample_task(self, rng)

    def generate(self, rng: np.random.Generator) -> Task | None:
        """One attempt at a problem; None if the random layout was infeasible."""
        raise NotImplementedError

    rect = staticmethod(tasks.rect)
    place_rect = staticmethod(tasks.place_rect)
    against_wall = staticmethod(tasks.against_wall)
    place_robot = staticmethod(tasks.place_robot)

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
        """`count` objects named `<type><i>` on the free floor (tasks.py)."""
        return tasks.scatter_movables(self, rng, type_, count, width, length, occupied, gap)

    def scatter_obstacles(
        self, rng: np.random.Generator, occupied: list[np.ndarray]
    ) -> dict[Object, np.ndarray] | None:
        """Clutter: obstacles that are not part of the goal."""
        return tasks.scatter_obstacles(self, rng, occupied)

    def finish_task(
        self,
        rng: np.random.Generator,
        movables: dict[Object, np.ndarray],
        containers: dict[Object, np.ndarray],
        goal_container: Object,
        occupied: list[np.ndarray] | None = None,
    ) -> Task | None:
        """Add clutter and the robot, and set the goal: every movable In the container."""
        return tasks.finish_task(self, rng, movables, containers, goal_container, occupied)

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

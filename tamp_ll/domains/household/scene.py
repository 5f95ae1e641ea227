"""Problem generation helpers: a room, furniture against walls, objects on faces, the robot.

Layouts are built analytically (footprints on the floor, rectangles on faces) so every
object starts exactly at rest; `HouseholdDomain.step` then checks everything with physics.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from tamp_ll.core.structs import GroundAtom, Object, State, Task, Type
from tamp_ll.domains.household import bodies
from tamp_ll.domains.household import geometry as geo
from tamp_ll.domains.household.catalog import (
    CONTAINER,
    EXTENTS,
    FLOOR,
    POS,
    ROBOT,
    spec_of,
)
from tamp_ll.domains.household.kinematics import (
    REACHABLE_DISTANCE,
    entity_vector,
    hand_home,
    reach_distance,
    upright_box,
    yaw_of,
)
from tamp_ll.domains.household.physics import ROBOT_RADIUS

PLACEMENT_TRIES = 60  # poses tried for one body before the layout is abandoned
WALL_GAP = 0.01  # furniture stands this far from the wall
ROBOT_CLEARANCE = 0.05  # the robot starts at least this far from every footprint
# Yaws that turn a body's back (local -x) to wall i: -x, +x, -y, +y.
WALL_YAWS = (0.0, math.pi, math.pi / 2, -math.pi / 2)


@dataclass(frozen=True)
class Range:
    """A closed interval to draw from."""

    low: float
    high: float

    def sample(self, rng: np.random.Generator) -> float:
        """Uniform draw."""
        return float(rng.uniform(self.low, self.high))


def as_range(value: Sequence[float] | Range) -> Range:
    """Accept [low, high] lists from configs."""
    if isinstance(value, Range):
        return value
    low, high = (float(v) for v in value)
    if low > high:
        raise ValueError(f"range [{low}, {high}] is empty")
    return Range(low, high)


def as_count(value: Sequence[int]) -> tuple[int, int]:
    """Accept [low, high] counts from configs (inclusive, low >= 0)."""
    low, high = (int(v) for v in value)
    if not 0 <= low <= high:
        raise ValueError(f"count range [{low}, {high}] needs 0 <= low <= high")
    return low, high


def sample_count(rng: np.random.Generator, counts: tuple[int, int]) -> int:
    """Uniform integer in an inclusive range."""
    return int(rng.integers(counts[0], counts[1] + 1))


def sample_extents(rng: np.random.Generator, ranges: Sequence[Range]) -> np.ndarray:
    """One draw per axis."""
    return np.array([r.sample(rng) for r in ranges])


def flags_for(type_: Type, **values: float) -> list[float]:
    """The type-specific flags after the geometry, zeros unless given."""
    names = type_.feature_names[10:]
    return [float(values.get(name, 0.0)) for name in names]


@dataclass
class Scene:
    """A layout under construction."""

    rng: np.random.Generator
    width: float
    length: float
    objects: dict[Object, np.ndarray] = field(default_factory=dict)
    floor_boxes: list[geo.Box] = field(default_factory=list)  # occupied floor, incl. zones
    face_boxes: dict[tuple[str, float], list[geo.Box]] = field(default_factory=dict)

    def __post_init__(self) -> None:
        floor = Object("floor", FLOOR)
        extents = [self.width, self.length, bodies.FLOOR_THICKNESS]
        center = [0.0, 0.0, -bodies.FLOOR_THICKNESS / 2]
        self.objects[floor] = entity_vector(center, 0.0, extents, flags_for(FLOOR))

    # ----- floor placements ---------------------------------------------------------------
    def wall_pose(
        self,
        extents: np.ndarray,
        wall: int,
        z: float,
        along: float | None = None,
        side_gap: float = 0.0,
    ) -> tuple[np.ndarray, float] | None:
        """Centre and yaw of a body with its back against `wall`, at least `side_gap` from
        the walls beside it; None if it cannot fit."""
        ex, ey = float(extents[0]), float(extents[1])
        half_wall = (self.length if wall < 2 else self.width) / 2
        span = half_wall - ey / 2 - side_gap
        if span < 0:
            return None
        offset = float(self.rng.uniform(-span, span)) if along is None else along
        depth = (self.width if wall < 2 else self.length) / 2 - ex / 2 - WALL_GAP
        local = {0: (-depth, offset), 1: (depth, -offset), 2: (offset, -depth), 3: (-offset, depth)}
        x, y = local[wall]
        return np.array([x, y, z]), WALL_YAWS[wall]

    @staticmethod
    def along_wall(vec: np.ndarray, wall: int) -> float:
        """The offset along `wall` of a wall-mounted body (inverse of `wall_pose`)."""
        x, y = float(vec[POS][0]), float(vec[POS][1])
        return {0: y, 1: -y, 2: x, 3: -x}[wall]

    def add_at_wall(
        self, obj: Object, extents: np.ndarray, wall: int, along: float, flags: Sequence[float]
    ) -> bool:
        """Put a floor body against `wall` at offset `along` (clamped to the wall)."""
        half_wall = (self.length if wall < 2 else self.width) / 2
        span = half_wall - float(extents[1]) / 2
        if span < 0:
            return False
        pose = self.wall_pose(
            extents, wall, float(extents[2]) / 2, float(np.clip(along, -span, span))
        )
        assert pose is not None
        box = geo.Box(pose[0], pose[1], extents)
        if any(geo.rects_overlap(box, b) for b in self.floor_boxes):
            return False
        self.objects[obj] = entity_vector(pose[0], pose[1], extents, flags)
        self.floor_boxes.append(box)
        return True

    def add_against_wall(
        self,
        obj: Object,
        extents: np.ndarray,
        flags: Sequence[float] = (),
        walls: Sequence[int] = (0, 1, 2, 3),
        z: float | None = None,
        on_floor: bool = True,
        zone_depth: float = 0.0,
        side_gap: float = 0.0,
    ) -> bool:
        """Put a body against a random wall of `walls`, clear of the occupied floor.

        `zone_depth` keeps a strip that deep in front of it free (door swings, approach), and
        `side_gap` keeps it that far from the walls beside it (an opened door's edge).
        `on_floor=False` (windows) leaves the floor free.
        """
        height = float(extents[2]) / 2 if z is None else z
        for _ in range(PLACEMENT_TRIES):
            wall = int(walls[int(self.rng.integers(len(walls)))])
            pose = self.wall_pose(extents, wall, height, side_gap=side_gap)
            if pose is None:
                return False
            center, yaw = pose
            box = geo.Box(center, yaw, extents)
            zone = self._front_zone(box, zone_depth)
            if on_floor and any(geo.rects_overlap(box, b) for b in self.floor_boxes):
                continue
            if zone is not None and any(geo.rects_overlap(zone, b) for b in self.floor_boxes):
                continue
            self.objects[obj] = entity_vector(center, yaw, extents, flags)
            if on_floor:
                self.floor_boxes.append(box)
            if zone is not None:
                self.floor_boxes.append(zone)
            return True
        return False

    @staticmethod
    def _front_zone(box: geo.Box, depth: float) -> geo.Box | None:
        if depth <= 0:
            return None
        offset = geo.from_frame(np.array([box.half[0] + depth / 2, 0.0, 0.0]), box.center, box.yaw)
        extents = np.array([depth, box.extents[1], box.extents[2]])
        return geo.Box(offset, box.yaw, extents)

    def add_free(
        self,
        obj: Object,
        extents: np.ndarray,
        flags: Sequence[float] = (),
        gap: float = 0.0,
        wall_gap: float = 0.0,
        yaw: float | None = None,
    ) -> bool:
        """Put a body anywhere on the free floor, `gap` from others and `wall_gap` from walls."""
        for _ in range(PLACEMENT_TRIES):
            angle = float(self.rng.uniform(-math.pi, math.pi)) if yaw is None else yaw
            limit = np.array([self.width, self.length]) / 2 - wall_gap
            xy = self.rng.uniform(-limit, limit)
            box = geo.Box(np.array([xy[0], xy[1], float(extents[2]) / 2]), angle, extents)
            corners = geo.corners(box)[:, :2]
            if np.any(np.abs(corners) > limit):
                continue
            if any(geo.rects_overlap(box, b, gap) for b in self.floor_boxes):
                continue
            self.objects[obj] = entity_vector(box.center, angle, extents, flags)
            self.floor_boxes.append(box)
            return True
        return False

    def add_near(
        self,
        obj: Object,
        extents: np.ndarray,
        anchor: np.ndarray,
        distance: float,
        flags: Sequence[float] = (),
    ) -> bool:
        """Put a floor body about `distance` in front of a wall-mounted anchor (a door)."""
        anchor_yaw = yaw_of(anchor)
        width = float(anchor[EXTENTS][1])
        for _ in range(PLACEMENT_TRIES):
            lateral = float(self.rng.uniform(-width, width))
            local = np.array([float(anchor[EXTENTS][0]) / 2 + distance, lateral, 0.0])
            center = geo.from_frame(local, anchor[POS], anchor_yaw)
            center[2] = float(extents[2]) / 2
            angle = float(self.rng.uniform(-math.pi, math.pi))
            box = geo.Box(center, angle, extents)
            limit = np.array([self.width, self.length]) / 2
            if np.any(np.abs(geo.corners(box)[:, :2]) > limit):
                continue
            if any(geo.rects_overlap(box, b) for b in self.floor_boxes):
                continue
            self.objects[obj] = entity_vector(center, angle, extents, flags)
            self.floor_boxes.append(box)
            return True
        return False

    # ----- objects on faces ---------------------------------------------------------------
    def add_on(
        self,
        obj: Object,
        extents: np.ndarray,
        support: Object,
        face: geo.Face,
        flags: Sequence[float] = (),
        gap: float = 0.02,
        yaw: float | None = None,
        margin: float = 0.0,
    ) -> bool:
        """Rest a movable on a face of `support` (face in its frame), wholly on the face.

        `margin` keeps the object that far inside the face's edges.
        """
        svec = self.objects[support]
        syaw = yaw_of(svec)
        key = (support.name, round(face.z, 6))
        taken = self.face_boxes.setdefault(key, [])
        for _ in range(PLACEMENT_TRIES):
            angle = float(self.rng.uniform(-math.pi, math.pi)) if yaw is None else yaw
            half = np.asarray(face.half_xy) - margin
            if np.any(half <= 0):
                return False
            local_xy = np.asarray(face.center_xy) + self.rng.uniform(-half, half)
            local_center = np.array([local_xy[0], local_xy[1], face.z + float(extents[2]) / 2])
            local_box = geo.Box(local_center, angle, extents)
            corners = geo.corners(local_box)[:, :2] - np.asarray(face.center_xy)
            if np.any(np.abs(corners) > half):
                continue
            if any(geo.rects_overlap(local_box, b, gap) for b in taken):
                continue
            center = geo.from_frame(local_center, svec[POS], syaw)
            self.objects[obj] = entity_vector(center, geo.wrap_angle(angle + syaw), extents, flags)
            taken.append(local_box)
            if support.type == FLOOR:
                self.floor_boxes.append(geo.Box(center, angle + syaw, extents))
            return True
        return False

    # ----- robot and task -----------------------------------------------------------------
    def add_robot(self, tries: int = 400) -> bool:
        """A base pose clear of everything from which nothing is reachable."""
        boxes = [(o, upright_box(v)) for o, v in self.objects.items() if o.type != FLOOR]
        limit = np.array([self.width, self.length]) / 2 - ROBOT_RADIUS
        for _ in range(tries):
            xy = self.rng.uniform(-limit, limit)
            yaw = float(self.rng.uniform(-math.pi, math.pi))
            if any(
                geo.footprint_distance(xy, box) <= ROBOT_RADIUS + ROBOT_CLEARANCE
                for _, box in boxes
            ):
                continue
            robot = np.concatenate([[xy[0], xy[1], yaw], hand_home(xy[0], xy[1]), [1.0]])
            if any(
                reach_distance(robot, o, v) <= REACHABLE_DISTANCE
                for o, v in self.objects.items()
                if o.type != FLOOR
            ):
                continue
            self.objects[ROBOT] = robot
            return True
        return False

    def task(self, goal: Sequence[GroundAtom], domain_name: str) -> Task:
        """The finished problem."""
        return Task(State(dict(self.objects)), frozenset(goal), domain_name)


def faces_of(obj: Object, vec: np.ndarray, inside: bool = False) -> list[geo.Face]:
    """Support faces (or interior floors, `inside=True`) of a body, in its frame."""
    spec = spec_of(obj)
    levels = bodies.levels_of(spec.kind, vec[EXTENTS], spec.levels)
    if inside:
        assert obj.type.is_subtype_of(CONTAINER)
        return bodies.inside_faces(spec.kind, vec[EXTENTS], levels)
    return bodies.support_faces(spec.kind, vec[EXTENTS], levels)


def region_under(vec: np.ndarray, inset: float) -> geo.Face:
    """The floor under a wall-aligned body as a face of the floor (floor frame = world).

    `inset` keeps clear of the body's legs.
    """
    rotation = np.abs(geo.rot2(yaw_of(vec)))
    half = rotation @ (np.asarray(vec[EXTENTS][:2]) / 2) - inset
    center = (float(vec[POS][0]), float(vec[POS][1]))
    return geo.Face(bodies.FLOOR_THICKNESS / 2, center, (float(half[0]), float(half[1])))

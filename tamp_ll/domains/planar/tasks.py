"""Planar task generation: rectangles placed at random on the free floor, clutter, the robot
and the goal, and retrying a domain's generator until a layout is valid."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from tamp_ll.core.structs import GroundAtom, Object, State, Task, Type
from tamp_ll.domains.planar import geometry as geo
from tamp_ll.domains.planar.symbolic import IN
from tamp_ll.domains.planar.types import OBSTACLE, ROBOT, corners_of, rect_pose
from tamp_ll.domains.planar.validators import Range

if TYPE_CHECKING:
    from tamp_ll.domains.planar.world import PlanarDomain

# `against_wall` leaves this hair of a gap so rounding never puts a corner outside the room.
WALL_FLUSH_GAP = 1e-9
SCATTER_TRIES = 50  # layouts tried per object when its approach zone is blocked
TASK_GENERATION_TRIES = 200  # random layouts tried per problem before giving up
MAX_CLUTTER_FRACTION = 0.25  # obstacles may cover at most this share of the room
# Random sequential placement of rectangles jams near 55% coverage: fewer objects than this
# (each with its gap) never fit, and trying would take minutes (domain.num_objects=[1000,1000]).
RANDOM_PACKING_FRACTION = 0.55
NO_CLUTTER_SIZE = (1.0, 1.0)  # obstacle size of domains without a clutter option


def sample_task(domain: PlanarDomain, rng: np.random.Generator) -> Task:
    """Retry the domain's generator until it produces a valid layout (bounded)."""
    for _ in range(TASK_GENERATION_TRIES):
        task = domain.generate(rng)
        if task is not None:
            return task
    raise RuntimeError(
        f"{domain.name}: no valid layout in {TASK_GENERATION_TRIES} tries; the sizes, "
        "counts or clutter do not fit in the room"
    )


def sample_count(rng: np.random.Generator, counts: tuple[int, int]) -> int:
    """Uniform integer in an inclusive count range."""
    return int(rng.integers(counts[0], counts[1] + 1))


def rect(x: float, y: float, w: float, l: float, yaw: float) -> np.ndarray:
    """Feature vector of a resting rectangle."""
    return np.array([x, y, w, l, geo.wrap_angle(yaw), 0.0])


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
        vec = rect(float(x), float(y), w, l, angle)
        corners = corners_of(vec)
        if np.any(corners < wall_gap) or np.any(corners > geo.ROOM_SIZE - wall_gap):
            continue
        if any(geo.polygons_overlap(corners, other, gap) for other in occupied):
            continue
        return vec
    return None


def scatter_movables(
    domain: PlanarDomain,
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
            vec = place_rect(rng, w, l, occupied, gap=gap)
            if vec is None:
                return None
            zone = domain.approach_zone(type_, vec)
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


def against_wall(rng: np.random.Generator, w: float, l: float) -> np.ndarray:
    """A rectangle flush with a random wall, its length along the wall, local -x facing it."""
    yaw = float(rng.integers(4)) * math.pi / 2
    half_room = geo.ROOM_SIZE / 2
    offset = float(rng.uniform(-(half_room - l / 2), half_room - l / 2))
    local = np.array([-(half_room - w / 2 - WALL_FLUSH_GAP), offset])
    center = np.full(2, half_room) + geo.rotation(yaw) @ local
    return rect(float(center[0]), float(center[1]), w, l, yaw)


def scatter_obstacles(
    domain: PlanarDomain, rng: np.random.Generator, occupied: list[np.ndarray]
) -> dict[Object, np.ndarray] | None:
    """Clutter: obstacles that are not part of the goal."""
    result = {}
    for i in range(domain.num_obstacles):
        size = domain.obstacle_size
        vec = place_rect(rng, size.sample(rng), size.sample(rng), occupied, gap=0.2)
        if vec is None:
            return None
        result[Object(f"obstacle{i}", OBSTACLE)] = vec
        occupied.append(corners_of(vec))
    return result


def place_robot(
    rng: np.random.Generator, entities: dict[Object, np.ndarray], tries: int = 500
) -> np.ndarray | None:
    """A collision-free robot pose from which nothing is reachable yet."""
    for _ in range(tries):
        x, y = rng.uniform(geo.ROBOT_RADIUS, geo.ROOM_SIZE - geo.ROBOT_RADIUS, size=2)
        yaw = float(rng.uniform(-math.pi, math.pi))
        center = np.array([x, y])
        if any(
            geo.disc_hits_rect(center, geo.ROBOT_RADIUS, *rect_pose(v)) for v in entities.values()
        ):
            continue
        base, tip = geo.gripper_base(x, y, yaw), geo.gripper_tip(x, y, yaw, 1.0)
        if any(geo.segment_hits_rect(base, tip, *rect_pose(v)) for v in entities.values()):
            continue
        return np.array([x, y, yaw, 1.0, 0.0])
    return None


def finish_task(
    domain: PlanarDomain,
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
    obstacles = scatter_obstacles(domain, rng, occupied)
    if obstacles is None:
        return None
    entities = {**movables, **containers, **obstacles}
    robot = place_robot(rng, entities)
    if robot is None:
        return None
    state = State({ROBOT: robot, **entities})
    goal = frozenset(GroundAtom(IN, (o, goal_container)) for o in movables)
    return Task(state, goal, domain.name)

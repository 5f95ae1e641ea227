"""The planar feature sets: what a sampler of NavigateTo / Pick / Place is conditioned on.

A planar domain composes one feature set, chosen per run by the `features` config group
(conf/features/): `operator`, the paper's (the robot, the carried object and the operator's
own objects, raw), or `scene`, which also sees the rest of the scene, all in the target's
frame. Aux signals are not features: they live in aux.py.

The *target* of a planar operator is its last object: NavigateTo(target), Pick(o) and
Place(o, c) act on target, o and c. `scene` expresses everything in the target's frame and
keeps only the target's own world pose, for two reasons: the room's walls are fixed in the
world, so that pose is where the walls enter (the walls are also given explicitly, as
clearances), and the world-frame aux signals must stay a function of the features (samplers
cache candidates and their scores per feature vector; core/interfaces.py).

The rest of the scene is a fixed-size, permutation-invariant summary: the SCENE_NEIGHBORS
objects nearest the target's centre (in its frame, padded, with a mask) among those within
SCENE_RADIUS of its outline, or (`summary=occupancy`) an occupancy grid of the container's
interior (its free space). docs/architecture.md ("Feature groups") says why these
summaries and sizes.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from tamp_ll.core.interfaces import (
    DEFAULT_FEATURE_GROUP,
    FEATURE_GROUP_SEPARATOR,
    NEAREST_SUMMARY,
    OCCUPANCY_SUMMARY,
    SCENE_FEATURE_GROUP,
    parse_feature_spec,
)
from tamp_ll.core.structs import GroundOperator, Object, State
from tamp_ll.domains.neighbors import neighbor_block
from tamp_ll.domains.planar import geometry as geo
from tamp_ll.domains.planar.types import (
    CONTAINER,
    ENTITY,
    EXTENSION_IDX,
    HAND_EMPTY_IDX,
    HELD,
    PAYLOAD_DIM,
    PAYLOAD_NAMES,
    RECT_FEATURES,
    ROBOT,
    ROBOT_FEATURES,
    YAW,
    L,
    W,
    rect_pose,
)

if TYPE_CHECKING:
    from tamp_ll.domains.planar.world import PlanarDomain

OPERATOR = DEFAULT_FEATURE_GROUP
SCENE = SCENE_FEATURE_GROUP
FEATURE_GROUPS = (OPERATOR, SCENE)
# The scene names carry their group ("scene:target.x"), so the feature names a bank records
# say which group its models read (core/interfaces.py: feature_group_of).
SCENE_PREFIX = f"{SCENE}{FEATURE_GROUP_SEPARATOR}"

# NavigateTo stands the robot up to NAV_MARGIN (world.py) beyond the target's outline along
# its axes, and the robot's disc reaches ROBOT_RADIUS further: objects whose nearest point
# is farther than that from the outline are out of the way of where the robot stands.
SCENE_RADIUS = (geo.ROBOT_RADIUS + geo.GRIPPER_MAX_LENGTH) + geo.ROBOT_RADIUS
# Books and boxes have at most 5 objects, so 4 neighbours are every other object when one
# is carried or targeted; blocks (9-10) see the 4 nearest.
SCENE_NEIGHBORS = 4
# A region slot per pocket: a tray has two, every other container one (its interior).
SCENE_REGIONS = 2
# The occupancy alternative (`+features.summary=occupancy`): the container's free space as a
# cells x cells grid over its interior, in its own frame; each cell holds the share of its
# OCCUPANCY_SUBSAMPLES^2 points covered by another object. 8 x 8 over a shelf of at most
# 5 x 10 makes cells of at most 0.63 x 1.25, and 4 x 4 points per cell resolve a 0.5-wide
# book's edge to about 0.16.
OCCUPANCY_CELLS = 8
OCCUPANCY_SUBSAMPLES = 4
SCENE_CACHE = "planar_scene_features"  # state.cache key: features per operator objects
POSE_NAMES = ("x", "y", "cos", "sin")  # a pose in the target's frame
SHAPE_NAMES = ("w", "l")
WALL_NAMES = ("wall_px", "wall_nx", "wall_py", "wall_ny")  # clearance of each local side
REGION_NAMES = ("x", "y", "w", "l", "mask")
NEIGHBOR_NAMES = (*POSE_NAMES, *SHAPE_NAMES, "container", "mask")


# ----- frames ---------------------------------------------------------------------------
def to_target_frame(points: np.ndarray, target: np.ndarray) -> np.ndarray:
    """World points (n, 2) in the frame of a rectangle feature vector `target`."""
    return (np.atleast_2d(points) - target[:2]) @ geo.rotation(float(target[YAW]))


def from_target_frame(points: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Points (n, 2) of the target's frame back in the world."""
    return np.atleast_2d(points) @ geo.rotation(float(target[YAW])).T + target[:2]


def relative_pose(vec: np.ndarray, yaw: float, target: np.ndarray) -> np.ndarray:
    """[x, y, cos, sin] of a pose (centre vec[:2], heading yaw) in the target's frame."""
    local = to_target_frame(vec[:2], target)[0]
    turn = yaw - float(target[YAW])
    return np.array([local[0], local[1], math.cos(turn), math.sin(turn)])


def wall_clearances(target: np.ndarray) -> list[float]:
    """Free distance from the midpoint of each local side (+x, -x, +y, -y) to the walls."""
    x, y, w, l, yaw = rect_pose(target)
    c, s = math.cos(yaw), math.sin(yaw)
    sides = ((c, s, w / 2), (-c, -s, w / 2), (-s, c, l / 2), (s, -c, l / 2))
    return [_clearance(x + nx * half, y + ny * half, nx, ny) for nx, ny, half in sides]


def _clearance(px: float, py: float, nx: float, ny: float) -> float:
    """Distance from (px, py) along the unit normal (nx, ny) to the room's walls."""
    far = geo.ROOM_SIZE
    for p, n in ((px, nx), (py, ny)):
        if n > 1e-12:
            far = min(far, (geo.ROOM_SIZE - p) / n)
        elif n < -1e-12:
            far = min(far, -p / n)
    return max(far, 0.0)


# ----- feature sets ---------------------------------------------------------------------
@dataclass(frozen=True)
class OperatorFeatures:
    """The paper's features: robot, carried object (robot frame), operator objects, raw."""

    group: ClassVar[str] = OPERATOR

    def names(self, ground_op: GroundOperator) -> tuple[str, ...]:
        """robot.*, payload.*, then arg<i>.* per operator object (matches `compute`)."""
        names = [f"robot.{n}" for n in ROBOT_FEATURES] + [f"payload.{n}" for n in PAYLOAD_NAMES]
        for i, obj in enumerate(ground_op.objects):
            names += [f"arg{i}.{n}" for n in obj.type.feature_names]
        return tuple(names)

    def compute(self, domain: PlanarDomain, state: State, objects: Sequence[Object]) -> np.ndarray:
        """Robot features, the payload, then each operator object's rectangle features."""
        return np.concatenate(
            [state[ROBOT], payload_features(domain, state)] + [state[o] for o in objects]
        )


def payload_features(domain: PlanarDomain, state: State) -> np.ndarray:
    """The carried object's [x, y, yaw] in the robot frame and its [w, l]; zeros if none.

    Where the robot can usefully stand, and how far it must extend, depends on what it
    carries and how; the operator's own objects do not say (NavigateTo(shelf) sees only
    the shelf).
    """
    held = domain.held_object(state)
    if held is None:
        return np.zeros(PAYLOAD_DIM)
    robot, vec = state[ROBOT], state[held]
    local = geo.to_frame(vec[:2], robot[:2], float(robot[2]))
    relative_yaw = geo.wrap_angle(float(vec[YAW] - robot[2]))
    return np.array([local[0], local[1], relative_yaw, vec[W], vec[L]])


@dataclass(frozen=True)
class SceneFeatures:
    """Everything in the target's frame: robot, payload, other arguments, the container's
    regions and a summary of the other objects (module docstring)."""

    neighbors: int = SCENE_NEIGHBORS
    radius: float = SCENE_RADIUS
    summary: str = NEAREST_SUMMARY  # nearest | occupancy
    cells: int = OCCUPANCY_CELLS  # summary=occupancy: grid cells per side

    @property
    def group(self) -> str:
        """`scene`, with its settings where they are not the defaults (`scene[k=8,r=2]`,
        `scene[occupancy=8]`), so a bank's feature names also say which settings its models
        read."""
        if self.summary == OCCUPANCY_SUMMARY:
            return f"{SCENE}[occupancy={self.cells}]"
        if (self.neighbors, self.radius) == (SCENE_NEIGHBORS, SCENE_RADIUS):
            return SCENE
        return f"{SCENE}[k={self.neighbors},r={self.radius:g}]"

    def names(self, ground_op: GroundOperator) -> tuple[str, ...]:
        """The layout of `compute`, each name prefixed with the group."""
        names = [f"target.{n}" for n in ("x", "y", "cos", "sin", *SHAPE_NAMES, "held")]
        names += [f"target.{n}" for n in WALL_NAMES]
        names += [f"robot.{n}" for n in (*POSE_NAMES, "hand_empty", "extension")]
        names += [f"payload.{n}" for n in ("present", *POSE_NAMES, *SHAPE_NAMES)]
        for i in range(len(ground_op.objects) - 1):
            names += [f"arg{i}.{n}" for n in (*POSE_NAMES, *SHAPE_NAMES, "held")]
        names += [f"container.{n}" for n in ("present", "is_target", *POSE_NAMES, *SHAPE_NAMES)]
        for j in range(SCENE_REGIONS):
            names += [f"region{j}.{n}" for n in REGION_NAMES]
        if self.summary == OCCUPANCY_SUMMARY:
            names += [f"occ{i}_{j}" for i in range(self.cells) for j in range(self.cells)]
        else:
            for j in range(self.neighbors):
                names += [f"near{j}.{n}" for n in NEIGHBOR_NAMES]
        prefix = self.group + FEATURE_GROUP_SEPARATOR
        return tuple(prefix + n for n in names)

    def compute(self, domain: PlanarDomain, state: State, objects: Sequence[Object]) -> np.ndarray:
        """Target, robot, payload, other arguments, container and regions, neighbours.

        Kept in the state's cache: the planner and the data records ask for the features of
        one state up to M times (each caller gets its own copy).
        """
        cached = state.cache.setdefault(SCENE_CACHE, {})
        key = tuple(objects)
        if key not in cached:
            cached[key] = self._compute(domain, state, key)
        return cached[key].copy()

    def _compute(self, domain: PlanarDomain, state: State, objects: Sequence[Object]) -> np.ndarray:
        """`compute`, uncached."""
        entities, table, is_container, row_of = entity_table(state)
        target_obj = objects[-1]
        target = state[target_obj]
        yaw = float(target[YAW])
        # Every entity's [x, y, cos, sin] in the target's frame at once.
        local = to_target_frame(table[:, :2], target)
        turn = table[:, YAW] - yaw
        poses = np.column_stack([local, np.cos(turn), np.sin(turn)])
        robot = state[ROBOT]
        parts = [
            target[:2],
            [math.cos(yaw), math.sin(yaw)],
            [target[W], target[L], target[HELD]],
            wall_clearances(target),
            relative_pose(robot, float(robot[2]), target),
            [robot[HAND_EMPTY_IDX], robot[EXTENSION_IDX]],
        ]
        held = domain.held_object(state)
        if held is None:
            parts.append(np.zeros(1 + len(POSE_NAMES) + len(SHAPE_NAMES)))
        else:
            i = row_of[held]
            parts += [[1.0], poses[i], table[i, [W, L]]]
        for obj in objects[:-1]:
            i = row_of[obj]
            parts += [poses[i], table[i, [W, L, HELD]]]
        container = None
        if is_container[row_of[target_obj]]:
            container = target_obj
        elif is_container.any():
            # The nearest container (the first of equally near ones: entities are sorted).
            candidates = np.flatnonzero(is_container)
            container = entities[candidates[np.argmin(np.hypot(*local[candidates].T))]]
        parts.append(self._container_block(domain, state, container, target_obj, poses, row_of))
        if self.summary == OCCUPANCY_SUMMARY:
            parts.append(self._container_occupancy(state, container, table, row_of, held))
            return np.concatenate([np.asarray(p, dtype=float).ravel() for p in parts])
        skip = {row_of[o] for o in (target_obj, held, container, *objects) if o in row_of}
        others = np.array([i for i in range(len(entities)) if i not in skip], dtype=int)
        half_size = np.array([target[W], target[L]]) / 2
        gaps = rect_distance(local[others], half_size) - 0.5 * np.hypot(
            table[others, W], table[others, L]
        )
        rows = np.column_stack(
            [poses[others], table[others][:, [W, L]], is_container[others].astype(float)]
        )
        parts.append(self.neighbor_block(rows, gaps))
        return np.concatenate([np.asarray(p, dtype=float).ravel() for p in parts])

    @staticmethod
    def _container_block(
        domain: PlanarDomain,
        state: State,
        container: Object | None,
        target_obj: Object,
        poses: np.ndarray,
        row_of: dict[Object, int],
    ) -> np.ndarray:
        """The container's pose and size, then its place regions, in the target's frame."""
        width = 2 + len(POSE_NAMES) + len(SHAPE_NAMES) + SCENE_REGIONS * len(REGION_NAMES)
        if container is None:
            return np.zeros(width)
        target, cvec = state[target_obj], state[container]
        block = [[1.0, float(container == target_obj)], poses[row_of[container]]]
        block.append([cvec[W], cvec[L]])
        regions = domain.place_regions(state, container)[:SCENE_REGIONS]
        for center, w, l in regions:
            local = to_target_frame(geo.from_frame(center, cvec[:2], float(cvec[YAW])), target)
            block.append([local[0, 0], local[0, 1], w, l, 1.0])
        block.append(np.zeros((SCENE_REGIONS - len(regions)) * len(REGION_NAMES)))
        return np.concatenate([np.asarray(b, dtype=float).ravel() for b in block])

    def neighbor_block(self, rows: np.ndarray, gaps: np.ndarray) -> np.ndarray:
        """The `neighbors` rows nearest the target's centre among those within `radius`,
        order-free (domains/neighbors.py); `rows` are [x, y, cos, sin, w, l, container] in
        the target's frame."""
        return neighbor_block(rows, gaps, self.neighbors, self.radius, len(NEIGHBOR_NAMES))

    def _container_occupancy(
        self,
        state: State,
        container: Object | None,
        table: np.ndarray,
        row_of: dict[Object, int],
        held: Object | None,
    ) -> np.ndarray:
        """The occupancy grid of the container's interior by every object but the container
        and the carried one, in the container's frame; zeros without a container."""
        if container is None:
            return np.zeros(self.cells * self.cells)
        cvec = state[container]
        skip = {row_of[o] for o in (container, held) if o in row_of}
        rows = np.array([i for i in range(len(table)) if i not in skip], dtype=int)
        local = to_target_frame(table[rows, :2], cvec)
        turn = table[rows, YAW] - float(cvec[YAW])
        rects = np.column_stack([local, np.cos(turn), np.sin(turn), table[rows][:, [W, L]]])
        return self.occupancy_block(rects, np.array([cvec[W], cvec[L]]) / 2)

    def occupancy_block(self, rects: np.ndarray, half_size: np.ndarray) -> np.ndarray:
        """The occupancy grid (row-major: local x, then y) of rectangles `rects` ([x, y, cos,
        sin, w, l] in a container's frame) over the container's interior (half sizes
        `half_size`): each cell's share of covered sample points.

        Order-free by construction, and an object wholly outside the interior adds nothing.
        """
        side = self.cells * OCCUPANCY_SUBSAMPLES
        ticks = (np.arange(side) + 0.5) / side * 2.0 - 1.0  # sample points in (-1, 1)
        px, py = np.meshgrid(ticks * half_size[0], ticks * half_size[1], indexing="ij")
        points = np.column_stack([px.ravel(), py.ravel()])
        x, y, c, s, w, l = (rects[:, [i]] for i in range(6))  # each (n, 1)
        dx, dy = points[:, 0] - x, points[:, 1] - y  # (n, points)
        # Each point in each rectangle's own frame: R(turn)^T (p - centre).
        u, v = c * dx + s * dy, -s * dx + c * dy
        covered = ((np.abs(u) <= w / 2) & (np.abs(v) <= l / 2)).any(axis=0)
        grid = covered.reshape(self.cells, OCCUPANCY_SUBSAMPLES, self.cells, OCCUPANCY_SUBSAMPLES)
        return grid.mean(axis=(1, 3)).ravel()


def rect_distance(points: np.ndarray, half_size: np.ndarray) -> np.ndarray:
    """Signed distance of points (n, 2) in a rectangle's frame to it (negative inside)."""
    q = np.abs(points) - half_size
    outside = np.hypot(*np.maximum(q, 0.0).T)
    return outside + np.minimum(q.max(axis=1), 0.0)


def entity_table(
    state: State,
) -> tuple[list[Object], np.ndarray, np.ndarray, dict[Object, int]]:
    """The state's entities (sorted), their feature rows, which are containers and each
    one's row (cached in the state)."""
    cached = state.cache.get("planar_entity_table")
    if cached is None:
        entities = state.objects_of_type(ENTITY)
        table = np.array([state[o] for o in entities], dtype=float).reshape(-1, len(RECT_FEATURES))
        kinds = np.array([o.type.is_subtype_of(CONTAINER) for o in entities], dtype=bool)
        rows = {obj: i for i, obj in enumerate(entities)}
        cached = state.cache["planar_entity_table"] = (entities, table, kinds, rows)
    return cached


FeatureSet = OperatorFeatures | SceneFeatures
# A `features` config node ({name: scene, neighbors: 4}) or just its group name.
FeatureSpec = str | Mapping[str, Any]


def feature_set(spec: FeatureSpec) -> FeatureSet:
    """The planar feature set of a `features` config node (or just its group name).

    `scene` takes `neighbors` (k), `radius`, `summary` (nearest | occupancy) and `cells`
    (SceneFeatures' defaults otherwise), e.g. `+features.neighbors=8`; `operator` has no
    settings.
    """
    settings = parse_feature_spec(
        spec,
        SCENE_NEIGHBORS,
        SCENE_RADIUS,
        OCCUPANCY_CELLS,
        summaries=(NEAREST_SUMMARY, OCCUPANCY_SUMMARY),
    )
    if settings.group == OPERATOR:
        return OperatorFeatures()
    return SceneFeatures(settings.neighbors, settings.radius, settings.summary, settings.cells)

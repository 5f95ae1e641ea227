"""The household sampler features and aux signals, one feature set per `features` group.

`operator` (the paper's): a sampler of a household controller sees the robot (7), the
carried object's geometry (10) and each of the operator's objects' geometry (10 each), named
by the object's role in the controller, so that generic models pool operators by
controller. `scene`: everything in the target's frame, the target's container descriptors
and the nearest other objects (SceneFeatures; docs/household.md, "Scene features"). Aux
signals are the intended targets of params, computed analytically, the same in both groups
(docs/household.md, "Features and aux signals").
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from tamp_ll.core.interfaces import (
    DEFAULT_FEATURE_GROUP,
    FEATURE_GROUP_SEPARATOR,
    SCENE_FEATURE_GROUP,
    parse_feature_spec,
)
from tamp_ll.core.structs import GroundOperator, Object, Operator, State
from tamp_ll.domains.household import bodies
from tamp_ll.domains.household import geometry as geo
from tamp_ll.domains.household.catalog import (
    BASE_X,
    BASE_YAW,
    ENTITY,
    EXTENTS,
    FLOOR,
    GEOMETRY_DIM,
    GEOMETRY_FEATURES,
    HAND,
    HAND_EMPTY,
    HELD_IDX,
    MOVABLE,
    POS,
    QUAT,
    ROBOT,
    ROBOT_FEATURES,
    spec_of,
)
from tamp_ll.domains.household.kinematics import (
    REACHABLE_DISTANCE,
    floor_of,
    grasp_point,
    held_object,
    nav_base,
    release_pose,
    shoulder,
    target_frame_nav,
    upright_box,
    yaw_of,
)
from tamp_ll.domains.household.physics import ROBOT_RADIUS
from tamp_ll.domains.household.symbolic import (
    CLEAN,
    CLOSE,
    GRASP,
    LOCK,
    NAVIGATE,
    OPEN,
    OPERATORS,
    PLACE_CONTROLLERS,
    PLACE_INSIDE,
    PLACE_NEXT_TO,
    PLACE_ON_TOP,
    PLACE_UNDER,
    TARGET_FRAME_OPERATORS,
)
from tamp_ll.domains.neighbors import neighbor_block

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


def payload(state: State) -> np.ndarray:
    """The carried object's geometry (10), zeros when the hand is empty."""
    held = held_object(state)
    return np.zeros(GEOMETRY_DIM) if held is None else state[held][:GEOMETRY_DIM].copy()


def features(state: State, objects: Sequence[Object]) -> np.ndarray:
    """Robot (7), payload (10), then each operator object's geometry (10 each)."""
    parts = [state[ROBOT], payload(state)]
    parts += [state[o][:GEOMETRY_DIM] for o in objects]
    return np.concatenate(parts)


def feature_names(ground_op: GroundOperator) -> tuple[str, ...]:
    """`robot.*`, `payload.*`, then `<role>.*` for the controller's object roles."""
    roles = ROLES[ground_op.controller.name]
    names = [f"robot.{n}" for n in ROBOT_FEATURES]
    names += [f"payload.{n}" for n in GEOMETRY_FEATURES]
    names += [f"{role}.{n}" for role in roles for n in GEOMETRY_FEATURES]
    return tuple(names)


def aux_signals(state: State, ground_op: GroundOperator, params: np.ndarray) -> np.ndarray:
    """Intended targets: world frame and the target object's frame (no simulation)."""
    params = ground_op.controller.clip(params)
    name = ground_op.controller.name
    objs = ground_op.objects
    if name == NAVIGATE.name:
        vec = state[objs[0]]
        target_frame = target_frame_nav(ground_op.controller.param_names)
        x, y, yaw = nav_base(state, objs[0], params, target_frame)
        local = geo.to_frame(np.array([x, y, 0.0]), vec[POS], yaw_of(vec))[:2]
        distance = geo.footprint_distance(np.array([x, y]), upright_box(vec))
        relative = geo.wrap_angle(yaw - yaw_of(vec))
        return np.array([x, y, yaw, local[0], local[1], relative, distance])
    if name == GRASP.name:
        vec = state[objs[0]]
        hand = grasp_point(state, objs[0], params)
        local = geo.to_frame(hand, vec[POS], yaw_of(vec))
        gap = geo.point_box_distance(hand, upright_box(vec))
        reach = float(np.linalg.norm(hand - shoulder(state[ROBOT])))
        return np.concatenate([hand, local, [gap, reach]])
    if name in PLACE_CONTROLLERS:
        obj, target = objs[0], objs[1]
        if state[obj][HELD_IDX] < 0.5:
            return np.zeros(11)
        center, yaw, hand = release_pose(state, obj, target, params)
        tvec = state[target]
        local = geo.to_frame(center, tvec[POS], yaw_of(tvec))
        relative = geo.wrap_angle(yaw - yaw_of(tvec))
        reach = float(np.linalg.norm(hand - shoulder(state[ROBOT])))
        return np.concatenate([center, local, [yaw, relative], hand[:2], [reach]])
    return np.empty(0)


def _turned(points: np.ndarray, yaw: float, inverse: bool = False) -> np.ndarray:
    """The first two columns of rows (n, >= 2) turned by +yaw (`geo.from_frame`'s product),
    or by -yaw with `inverse` (`geo.to_frame`'s). One product per row, stacked: a single
    (n, 2) x (2, 2) product would round some entries differently in the last bit than the
    per-row form's product (another BLAS kernel), this one equals it bit for bit."""
    turn = geo.rot2(yaw) if inverse else geo.rot2(yaw).T
    return np.matmul(points[:, None, :2], turn)[:, 0]


def _norm3(rows: np.ndarray) -> np.ndarray:
    """Row norms of (n, 3), summed in the order `np.linalg.norm` sums one 3-vector."""
    return np.sqrt(rows[:, 0] * rows[:, 0] + rows[:, 1] * rows[:, 1] + rows[:, 2] * rows[:, 2])


def _wrap(angle: np.ndarray) -> np.ndarray:
    """`geo.wrap_angle` of every row (np.mod rounds as Python's float % does)."""
    return np.mod(angle + math.pi, 2 * math.pi) - math.pi


def aux_signals_batch(state: State, ground_op: GroundOperator, params: np.ndarray) -> np.ndarray:
    """`aux_signals` of every row of params (n, d) at once -> (n, D): the mixture scores a
    whole candidate batch with it, and the records' aux signals of one (state, operator)
    come from it. Each element is computed by the per-row form's operations in the same
    order (the frame products row by row, `math` for the angles, numpy's SIMD arctan2 and
    cos differ in the last bit), so it equals stacking `aux_signals` row by row
    (tests/domains/household/test_aux_batch.py)."""
    controller = ground_op.controller
    params = np.atleast_2d(np.asarray(params, dtype=float))
    params = np.clip(params, controller.low_array, controller.high_array)
    n, name, objs = len(params), controller.name, ground_op.objects
    robot = state[ROBOT]
    if name == NAVIGATE.name:
        vec = state[objs[0]]
        center, yaw_o = vec[POS], yaw_of(vec)
        if target_frame_nav(controller.param_names):
            angles = [yaw_o + bearing for bearing in params[:, 1].tolist()]
            dx = params[:, 0] * np.array([math.cos(a) for a in angles])
            dy = params[:, 0] * np.array([math.sin(a) for a in angles])
        else:
            dx, dy = params[:, 0], params[:, 1]
        xy = np.column_stack([center[0] + dx, center[1] + dy])
        yaw = np.array([math.atan2(-b, -a) for a, b in zip(dx.tolist(), dy.tolist(), strict=True)])
        local = _turned(xy - center[:2], yaw_o, inverse=True)
        gap = np.maximum(np.abs(local) - vec[EXTENTS][:2] / 2, 0.0)
        distance = np.hypot(gap[:, 0], gap[:, 1])
        return np.column_stack([xy, yaw, local, _wrap(yaw - yaw_o), distance])
    if name == GRASP.name:
        vec = state[objs[0]]
        center, yaw_o = vec[POS], yaw_of(vec)
        hand = params[:, :3].copy()
        hand[:, :2] = _turned(params, yaw_o)
        hand += center
        local = hand - center
        local[:, :2] = _turned(local, yaw_o, inverse=True)
        gap = _norm3(np.maximum(np.abs(local) - vec[EXTENTS] / 2, 0.0))
        reach = _norm3(hand - shoulder(robot))
        return np.column_stack([hand, local, gap, reach])
    if name in PLACE_CONTROLLERS:
        obj, target = objs[0], objs[1]
        if state[obj][HELD_IDX] < 0.5:
            return np.zeros((n, 11))
        tvec, vec = state[target], state[obj]
        tcenter, yaw_t = tvec[POS], yaw_of(tvec)
        center = params[:, :3].copy()
        center[:, :2] = _turned(params, yaw_t)
        center += tcenter
        yaw = yaw_of(vec)
        grip = geo.to_frame(robot[HAND], vec[POS], yaw)
        turned_grip = grip.copy()
        turned_grip[:2] = grip[:2] @ geo.rot2(yaw).T  # geo.from_frame's product
        hand = turned_grip + center
        local = center - tcenter
        local[:, :2] = _turned(local, yaw_t, inverse=True)
        angles = np.broadcast_to([yaw, geo.wrap_angle(yaw - yaw_t)], (n, 2))
        reach = _norm3(hand - shoulder(robot))
        return np.column_stack([center, local, angles, hand[:, :2], reach])
    return np.empty((n, 0))


# ----- feature sets (the `features` config group) -----------------------------------------
OPERATOR = DEFAULT_FEATURE_GROUP
SCENE = SCENE_FEATURE_GROUP
FEATURE_GROUPS = (OPERATOR, SCENE)
# Objects whose box is farther than this from the target's footprint can be neither within
# Reachable's distance of a base that reaches the target nor touched by that base's disc.
SCENE_RADIUS = REACHABLE_DISTANCE + ROBOT_RADIUS
SCENE_NEIGHBORS = 4  # as planar: the k nearest other objects
# features=scene +features.nav_params: NavigateTo params in the target's frame (the default)
# or the world frame of the paper's operator features
NAV_TARGET, NAV_WORLD = "target", "world"
NAV_FRAMES = (NAV_TARGET, NAV_WORLD)
MAX_LEVELS = 4  # level-height slots of a shelf or cabinet (the fridge has 3; shelves <= 4)
SCENE_CACHE = "household_scene_features"  # state.cache key: features per operator objects
ENTITY_CACHE = "household_entity_table"  # state.cache key: the entities' geometry rows
SIDE_ANGLES = np.array([0.0, math.pi, math.pi / 2, -math.pi / 2])  # +x, -x, +y, -y normals
FLAG_SLOTS = 2  # an entity's flags (held / open / dusty, locked), zero-padded
POSE_NAMES = ("x", "y", "z", "cos", "sin")  # a pose in the target's frame
EXTENT_NAMES = ("ex", "ey", "ez")
FLAG_NAMES = ("flag0", "flag1")
WALL_NAMES = ("wall_px", "wall_nx", "wall_py", "wall_ny")  # clearance of each local side
CONTAINER_NAMES = (
    "present", "ix", "iy", "iz", "iex", "iey", "iez", "levels",
    *(f"level{j}_z" for j in range(MAX_LEVELS)), "opens_top", "opens_front",
)  # fmt: skip
NEIGHBOR_NAMES = (*POSE_NAMES, *EXTENT_NAMES, "movable", "mask")


@dataclass(frozen=True)
class OperatorFeatures:
    """The paper's features (`features`, `feature_names` above) and the world-frame
    NavigateTo params."""

    group: ClassVar[str] = OPERATOR
    operators: ClassVar[tuple[Operator, ...]] = OPERATORS

    def names(self, ground_op: GroundOperator) -> tuple[str, ...]:
        """`robot.*`, `payload.*`, then `<role>.*` (feature_names)."""
        return feature_names(ground_op)

    def compute(self, state: State, objects: Sequence[Object]) -> np.ndarray:
        """Robot, payload, operator objects' geometry (features)."""
        return features(state, objects)


def target_of(state: State, objects: Sequence[Object]) -> Object:
    """The object a controller acts on: the second for Place* (the first is held), else the
    first (NavigateTo, Grasp's object, Open / Close / Lock, Clean's furniture).

    `features` gets no operator, and Grasp and Place* share argument types, so the held flag
    tells them apart, as their preconditions do (Holding(o) for Place*, HandEmpty for
    Grasp); the names (`SceneFeatures.names`) follow the same reading.
    """
    if len(objects) > 1 and objects[0].type.is_subtype_of(MOVABLE):
        if state[objects[0]][HELD_IDX] > 0.5:
            return objects[1]
    return objects[0]


def local_poses(vectors: np.ndarray, yaws: np.ndarray, target: np.ndarray) -> np.ndarray:
    """[x, y, z, cos, sin] of entity vectors (n, >= 3) with yaws (n,) in the target's frame."""
    yaw = yaw_of(target)
    c, s = math.cos(yaw), math.sin(yaw)
    delta = vectors[:, POS] - target[POS]
    x = delta[:, 0] * c + delta[:, 1] * s
    y = -delta[:, 0] * s + delta[:, 1] * c
    turn = yaws - yaw
    return np.column_stack([x, y, delta[:, 2], np.cos(turn), np.sin(turn)])


def local_pose(vec: np.ndarray, target: np.ndarray) -> np.ndarray:
    """[x, y, z, cos, sin] of one entity vector in the target's frame."""
    return local_poses(vec[None], np.array([yaw_of(vec)]), target)[0]


EntityTable = tuple[list[Object], np.ndarray, np.ndarray, np.ndarray]


def entity_table(state: State) -> EntityTable:
    """The state's entities but the floor (sorted), their geometry rows, yaws and which are
    movable (cached in the state: every operator's features read them)."""
    cached = state.cache.get(ENTITY_CACHE)
    if cached is None:
        entities = [o for o in state.objects_of_type(ENTITY) if o.type != FLOOR]
        table = np.array([state[o][:GEOMETRY_DIM] for o in entities], dtype=float)
        table = table.reshape(-1, GEOMETRY_DIM)
        yaws = np.array([geo.quat_yaw(row[QUAT]) for row in table], dtype=float)
        movable = np.array([float(o.type.is_subtype_of(MOVABLE)) for o in entities])
        cached = state.cache[ENTITY_CACHE] = (entities, table, yaws, movable)
    return cached


def flags(vec: np.ndarray) -> np.ndarray:
    """An entity's flags after its geometry, zero-padded to FLAG_SLOTS."""
    out = np.zeros(FLAG_SLOTS)
    extra = vec[GEOMETRY_DIM : GEOMETRY_DIM + FLAG_SLOTS]
    out[: len(extra)] = extra
    return out


def wall_clearances(state: State, target: np.ndarray) -> np.ndarray:
    """Free distance from the midpoint of each local side (+x, -x, +y, -y) of the target's
    footprint to the room's walls, along the side's outward normal."""
    floor = state[floor_of(state)]
    room_yaw = yaw_of(floor)
    center = geo.to_frame(target[POS], floor[POS], room_yaw)[:2]
    turn = yaw_of(target) - room_yaw + SIDE_ANGLES
    normals = np.column_stack([np.cos(turn), np.sin(turn)])  # (4, 2), in the room's frame
    half = target[EXTENTS][[0, 0, 1, 1]] / 2
    points = center + normals * half[:, None]
    half_room = floor[EXTENTS][:2] / 2
    with np.errstate(divide="ignore", invalid="ignore"):
        reach = (np.sign(normals) * half_room - points) / normals
    reach = np.where(np.abs(normals) > 1e-12, reach, np.inf)
    return np.maximum(reach.min(axis=1), 0.0)


def container_block(obj: Object, vec: np.ndarray) -> np.ndarray:
    """The target's container descriptors (zeros for a body with no interior or levels):
    its interior box (centre and size, own frame), its level count and level floor heights
    (padded to MAX_LEVELS) and the side it opens on (top, or front: its +x side)."""
    spec = spec_of(obj)
    extents = vec[EXTENTS]
    region = bodies.interior(spec.kind, extents)
    levels = bodies.levels_of(spec.kind, extents, spec.levels)
    block = np.zeros(len(CONTAINER_NAMES))
    if region is None and levels == 0:
        return block
    block[0] = 1.0
    if region is not None:
        block[1:4] = (region.low + region.high) / 2
        block[4:7] = region.high - region.low
    if levels:
        heights = bodies.level_floors(np.asarray(extents, dtype=float), levels)[:MAX_LEVELS]
        block[7] = levels
        block[8 : 8 + len(heights)] = heights
    opens_top = spec.kind in (bodies.OPEN_BOX, bodies.LIDDED_BOX)
    block[-2:] = (float(opens_top), float(not opens_top))
    return block


@dataclass(frozen=True)
class SceneFeatures:
    """Everything in the target's frame: the target (its world pose kept: the walls and the
    world-frame aux signals need it), its wall clearances and container descriptors, the
    robot, the payload, the other arguments and the nearest other objects."""

    neighbors: int = SCENE_NEIGHBORS
    radius: float = SCENE_RADIUS
    # NavigateTo's params: (distance, bearing) in the target's frame, or the paper's world
    # offset (dx, dy), so the features and the param frame can be measured apart (issue 34)
    nav_params: str = NAV_TARGET

    @property
    def operators(self) -> tuple[Operator, ...]:
        """The operators, their NavigateTo params in `nav_params`'s frame."""
        return TARGET_FRAME_OPERATORS if self.nav_params == NAV_TARGET else OPERATORS

    @property
    def group(self) -> str:
        """`scene`, with its settings where they are not the defaults (`scene[k=8,r=2]`,
        `scene[nav_params=world]`)."""
        settings = []
        if (self.neighbors, self.radius) != (SCENE_NEIGHBORS, SCENE_RADIUS):
            settings.append(f"k={self.neighbors},r={self.radius:g}")
        if self.nav_params != NAV_TARGET:
            settings.append(f"nav={self.nav_params}")
        return f"{SCENE}[{','.join(settings)}]" if settings else SCENE

    def names(self, ground_op: GroundOperator) -> tuple[str, ...]:
        """The layout of `compute`, each name prefixed with the group."""
        roles = ROLES[ground_op.controller.name]
        names = [f"target.{n}" for n in ("x", "y", "z", "cos", "sin", *EXTENT_NAMES)]
        names += [f"target.{n}" for n in (*FLAG_NAMES, *WALL_NAMES)]
        names += [f"container.{n}" for n in CONTAINER_NAMES]
        names += [f"robot.{n}" for n in ("x", "y", "cos", "sin", "hand_x", "hand_y")]
        names += [f"robot.{n}" for n in ("hand_z", "hand_empty")]
        names += [f"payload.{n}" for n in ("present", *POSE_NAMES, *EXTENT_NAMES)]
        target_role = 1 if ground_op.controller.name in PLACE_CONTROLLERS else 0
        for role in (r for i, r in enumerate(roles) if i != target_role):
            names += [f"{role}.{n}" for n in (*POSE_NAMES, *EXTENT_NAMES, *FLAG_NAMES)]
        for j in range(self.neighbors):
            names += [f"near{j}.{n}" for n in NEIGHBOR_NAMES]
        prefix = self.group + FEATURE_GROUP_SEPARATOR
        return tuple(prefix + n for n in names)

    def compute(self, state: State, objects: Sequence[Object]) -> np.ndarray:
        """The features (cached in the state: the planner asks for one state's up to M
        times; each caller gets its own copy)."""
        cached = state.cache.setdefault(SCENE_CACHE, {})
        key = (self.group, tuple(objects))
        if key not in cached:
            cached[key] = self._compute(state, tuple(objects))
        return cached[key].copy()

    def _compute(self, state: State, objects: tuple[Object, ...]) -> np.ndarray:
        """`compute`, uncached."""
        target_obj = target_of(state, objects)
        target = state[target_obj]
        yaw = yaw_of(target)
        robot = state[ROBOT]
        base_turn = float(robot[BASE_YAW]) - yaw
        base = geo.to_frame(np.array([*robot[BASE_X : BASE_X + 2], 0.0]), target[POS], yaw)
        hand = geo.to_frame(robot[HAND], target[POS], yaw)
        parts: list[Any] = [
            target[POS],
            [math.cos(yaw), math.sin(yaw)],
            target[EXTENTS],
            flags(target),
            wall_clearances(state, target),
            container_block(target_obj, target),
            [base[0], base[1], math.cos(base_turn), math.sin(base_turn)],
            hand,
            [robot[HAND_EMPTY]],
        ]
        held = held_object(state)
        if held is None:
            parts.append(np.zeros(1 + len(POSE_NAMES) + len(EXTENT_NAMES)))
        else:
            vec = state[held]
            parts += [[1.0], local_pose(vec, target), vec[EXTENTS]]
        for obj in (o for o in objects if o != target_obj):
            vec = state[obj]
            parts += [local_pose(vec, target), vec[EXTENTS], flags(vec)]
        skip = {target_obj, held, *objects}
        entities, table, yaws, movable = entity_table(state)
        keep = np.array([o not in skip for o in entities], dtype=bool)
        rows, gaps = neighbor_rows(table[keep], yaws[keep], movable[keep], target)
        parts.append(self.neighbor_block(rows, gaps))
        return np.concatenate([np.asarray(p, dtype=float).ravel() for p in parts])

    def neighbor_block(self, rows: np.ndarray, gaps: np.ndarray) -> np.ndarray:
        """The `neighbors` rows nearest the target's centre among those whose gap is within
        `radius`, each with mask 1, padded with zero rows (domains/neighbors.py)."""
        return neighbor_block(rows, gaps, self.neighbors, self.radius, len(NEIGHBOR_NAMES))


def neighbor_rows(
    table: np.ndarray, yaws: np.ndarray, movable: np.ndarray, target: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Rows [x, y, z, cos, sin, ex, ey, ez, movable] of entities (geometry rows `table`) in
    the target's frame, and each one's gap: the distance from the target's footprint to its
    centre, less its footprint's half-diagonal."""
    poses = local_poses(table, yaws, target)
    rows = np.column_stack([poses, table[:, EXTENTS], movable])
    q = np.abs(poses[:, :2]) - target[EXTENTS][:2] / 2
    outside = np.hypot(*np.maximum(q, 0.0).T) + np.minimum(q.max(axis=1, initial=-np.inf), 0.0)
    gaps = outside - 0.5 * np.hypot(table[:, 7], table[:, 8])
    return rows, gaps


FeatureSet = OperatorFeatures | SceneFeatures
# A `features` config node ({name: scene, neighbors: 4}) or just its group name.
FeatureSpec = str | Mapping[str, Any]


def feature_set(spec: FeatureSpec) -> FeatureSet:
    """The household feature set of a `features` config node (or just its group name).

    `scene` takes `neighbors` (k) and `radius` (SceneFeatures' defaults otherwise);
    `operator` has no settings.
    """
    settings = parse_feature_spec(spec, SCENE_NEIGHBORS, SCENE_RADIUS, nav_frames=NAV_FRAMES)
    if settings.group == OPERATOR:
        return OperatorFeatures()
    return SceneFeatures(settings.neighbors, settings.radius, str(settings.nav_params))

"""The pybullet side: one DIRECT client per domain, a scene rebuilt from a State, queries.

The scene (static bodies and the shapes of the movables) is a function of the state's static
features, so it is rebuilt only when a state of another problem arrives (or on `rebuild`).
Before a physics settle the world is restored to the snapshot taken right after building
(no contact caches left from earlier simulations) and every pose is reset from the state,
so a step's result depends on what was simulated before only by the ~1e-10 m that
restoreState leaves behind; a fall or a long tumble, which would amplify that, settles in
a world built afresh (FRESH_DROP, FRESH_AFTER).
"""

from __future__ import annotations

import math
from itertools import count

import numpy as np
import pybullet as p
import pybullet_data

from tamp_ll.core.structs import Object, State
from tamp_ll.domains.household import bodies
from tamp_ll.domains.household.catalog import (
    BASE_X,
    BASE_Y,
    BASE_YAW,
    CONTAINER,
    EXTENTS,
    HAND,
    LOCKABLE,
    MOVABLE,
    OPEN_IDX,
    POS,
    QUAT,
    ROBOT,
    UrdfModel,
    spec_of,
)
from tamp_ll.domains.household.geometry import quat_matrix, yaw_quat

ROBOT_RADIUS = 0.25
ROBOT_HEIGHT = 1.0
HAND_RADIUS = 0.03
MOVABLE_MASS = 0.3
FRICTION = 0.9
# A can's rolling and spinning friction (m, the lever arm of the resisting torque; boxes have
# none). Without it a can lying on its side in pybullet rolls on for seconds and speeds up
# (up to 45 mm/s over 2 s from rest), and a can dropped into a bin ends wherever the
# rolling's chaos takes it (issue 35).
ROLLING_FRICTION = 0.001
TIME_STEP = 1.0 / 240.0
SOLVER_ITERATIONS = 20
COLLISION_TOL = 1e-3  # teleported bodies may touch; deeper than this is a collision
QUERY_MARGIN = 0.01  # broadphase box growth around a queried body
PARKED = (0.0, 0.0, -20.0)  # where the hand waits while an object settles
STATE_DECIMALS = 7  # settled poses are rounded, so float noise never reaches the state
# At rest (docs/household.md, "At rest", issue 35 for all but the first rule): every
# watched body slower than these for REST_STEPS consecutive steps; a body falling from rest
# reaches REST_SPEED in one step.
REST_SPEED = 0.005  # m/s
REST_SPIN = 0.05  # rad/s
REST_STEPS = 5
# ... and the released body supported: a body balanced on an edge is still for those steps
# and then tips off. Supported: its centre of mass at least SUPPORT_MARGIN inside the convex
# hull, seen from above, of its contact points (at most SUPPORT_CONTACT_DISTANCE apart: a
# box on a face gives the corners of the overlap) and, where those fall short, of the
# points of a SUPPORT_GRID^2 grid over it whose vertical meets another body at most
# SUPPORT_GAP under it (a contact manifold samples a can's or a mug's round bottom at 2-4
# points). Calm but unsupported: simulated on (checked again once calm and moved by
# SAME_POSE), so it falls, or fails at the settle's cap.
SUPPORT_MARGIN = 0.001  # m
SUPPORT_CONTACT_DISTANCE = 0.001  # m
SUPPORT_GRID = 6
SUPPORT_GAP = 0.002  # m
# A ray that starts less than ~2 mm inside a body still hits it (at fraction 0): the grid's
# rays start this far inside.
SUPPORT_RAY_INSET = 0.005  # m
SAME_POSE = 1e-4  # m (and quaternion entries): a support verdict holds while poses stay
HULL_RESOLUTION = 1e-6  # m: support points closer than this are one point of the hull
# ... and reproducible: pybullet's restoreState leaves solver state behind (the same settle
# differs by ~1e-10 m at its first step depending on what ran before), which a long tumble
# (a learned release 15 cm over a bin's floor) amplifies to centimetres and other outcomes.
# A settle longer than FRESH_AFTER steps is simulated again in a world built afresh
# (resetSimulation and rebuild, 4-9 ms), whose result no history changes, and that result
# stands. Released 5 mm over a face (the hand-crafted samplers), bodies rest in 6-30 steps.
# A release more than FRESH_DROP over what is under it (a fall, then a tumble) goes to the
# fresh world at once: the choice is then made before any simulation, so no history
# decides it (a leaky run may come to rest quickly where another tumbles for 0.7 s).
FRESH_AFTER = 48  # steps (0.2 s)
FRESH_DROP = 0.02  # m
# ... and the stored result itself at rest: every later step, and experiment=verify,
# restart the world from the stored poses with no contact history, and a body resting
# tilted on others (a book on a pile, a rag on a sink's edge) can hold only through the
# contacts its settle built up. Simulated HOLD_STEPS from the stored state (HOLD_TILTED_STEPS
# when the released body is tilted: a food box leaning in a trash can stays still for 1 s
# and then topples), no movable may move more than HOLD_TOL.
HOLD_STEPS = 48  # 0.2 s
HOLD_TOL = 0.001  # m
HOLD_TILT = 0.1  # rad: a body whose up axis is further than this from vertical is tilted
HOLD_TILTED_STEPS = 480  # 2 s, experiment=verify's check
SWEEP_STEP = 0.02  # a swept body is checked at least this often along its path
RAY_SKIP = 1e-4  # a segment check restarts this far past a body it ignores
DRIFT_EVERY = 12  # free_drift measures displacements every 50 ms
CLEAR_SPACING = 10.0  # movables parked this far apart while their contacts are cleared
ROBOT_COLOR = (0.2, 0.6, 0.3, 1.0)
HAND_COLOR = (0.95, 0.85, 0.1, 1.0)

_tokens = count()


def state_token(state: State) -> int:
    """A unique id of a state object (kept in its cache; ids of freed objects recur)."""
    token = state.cache.get("household_token")
    if token is None:
        token = state.cache["household_token"] = next(_tokens)
    return token


def layout_key(state: State) -> tuple:
    """What the built scene depends on: static bodies' features and the movables' shapes."""
    key = state.cache.get("household_layout")
    if key is None:
        items = []
        for obj in state.objects:
            if obj == ROBOT:
                continue
            vec = state[obj]
            if obj.type.is_subtype_of(MOVABLE):
                items.append((obj.name, obj.type.name, tuple(np.round(vec[EXTENTS], 9))))
            else:
                geometry = np.round(np.concatenate([vec[POS], vec[QUAT], vec[EXTENTS]]), 9)
                items.append((obj.name, obj.type.name, tuple(geometry)))
        key = state.cache["household_layout"] = tuple(items)
    return key


def panel_world_pose(
    vec: np.ndarray, kind: str, fraction: float | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(extents, position, quaternion) of a body's moving panel in the world: as its flag
    says, or `fraction` of the way from closed to open."""
    if fraction is None:
        pose = bodies.panel_pose(kind, vec[EXTENTS], bool(vec[OPEN_IDX] > 0.5))
    else:
        pose = bodies.panel_swing(kind, vec[EXTENTS], fraction)
    assert pose is not None
    size, offset, yaw_offset, pitch = pose
    yaw = _yaw_of(vec)
    c, s = math.cos(yaw), math.sin(yaw)
    position = vec[POS] + np.array(
        [c * offset[0] - s * offset[1], s * offset[0] + c * offset[1], offset[2]]
    )
    quat = np.array(p.getQuaternionFromEuler([0.0, pitch, yaw + yaw_offset]))
    return size, position, quat


def _yaw_of(vec: np.ndarray) -> float:
    x, y, z, w = (float(v) for v in vec[QUAT])
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


class PhysicsWorld:
    """A pybullet DIRECT client holding the scene of one problem at a time."""

    def __init__(self) -> None:
        self.client = p.connect(p.DIRECT)
        self.key: tuple | None = None
        self.body_of: dict[Object, int] = {}
        self.panel_of: dict[Object, int] = {}
        self.floor_body = -1
        self.robot_body = -1
        self.hand_body = -1
        self._pristine = -1
        self._synced: int | None = None  # token of the state the poses match
        self._moved: set[Object] = set()  # movables teleported by queries since the sync
        self.settled_steps = 0  # steps the last settle simulated
        self._shapes: dict[tuple, tuple[int, int]] = {}
        # Bodies loaded from a model: their box centre from the pybullet origin (state frame)
        # and their rest tilt (others: centred, upright).
        self._model_frame: dict[int, tuple[np.ndarray, tuple]] = {}

    def close(self) -> None:
        """Disconnect the client."""
        if self.client >= 0:
            try:
                p.disconnect(physicsClientId=self.client)
            except p.error:
                pass
            self.client = -1

    # ----- building -------------------------------------------------------------------
    def rebuild(self) -> None:
        """Build the scene afresh at the next `sync` (a world no earlier simulation touched)."""
        self.key = None

    def load(self, state: State) -> None:
        """Build the state's scene unless it is the one already built."""
        key = layout_key(state)
        if key == self.key:
            return
        c = self.client
        p.resetSimulation(physicsClientId=c)
        p.setGravity(0, 0, -9.81, physicsClientId=c)
        p.setPhysicsEngineParameter(
            fixedTimeStep=TIME_STEP,
            numSolverIterations=SOLVER_ITERATIONS,
            deterministicOverlappingPairs=1,
            physicsClientId=c,
        )
        self.body_of, self.panel_of, self._shapes = {}, {}, {}
        self._model_frame = {}
        for obj in state.objects:
            if obj != ROBOT:
                self._build(obj, state[obj])
        self.robot_body = self._primitive(
            p.GEOM_CYLINDER, (ROBOT_RADIUS, ROBOT_HEIGHT), ROBOT_COLOR, 0.0
        )
        self.hand_body = self._primitive(p.GEOM_SPHERE, (HAND_RADIUS,), HAND_COLOR, 0.0)
        self._pristine = p.saveState(physicsClientId=c)
        self.key = key
        self._synced = None

    def _shape(self, geom: int, dims: tuple, color: tuple) -> tuple[int, int]:
        cache_key = (geom, dims, color)
        if cache_key not in self._shapes:
            c = self.client
            if geom == p.GEOM_BOX:
                col = p.createCollisionShape(geom, halfExtents=dims, physicsClientId=c)
                vis = p.createVisualShape(
                    geom, halfExtents=dims, rgbaColor=color, physicsClientId=c
                )
            elif geom == p.GEOM_CYLINDER:
                r, h = dims
                col = p.createCollisionShape(geom, radius=r, height=h, physicsClientId=c)
                vis = p.createVisualShape(
                    geom, radius=r, length=h, rgbaColor=color, physicsClientId=c
                )
            else:
                col = p.createCollisionShape(geom, radius=dims[0], physicsClientId=c)
                vis = p.createVisualShape(geom, radius=dims[0], rgbaColor=color, physicsClientId=c)
            self._shapes[cache_key] = (col, vis)
        return self._shapes[cache_key]

    def _primitive(self, geom: int, dims: tuple, color: tuple, mass: float) -> int:
        col, vis = self._shape(geom, dims, color)
        body = p.createMultiBody(
            mass, col, vis, basePosition=PARKED, useMaximalCoordinates=True,
            physicsClientId=self.client,
        )  # fmt: skip
        p.changeDynamics(body, -1, lateralFriction=FRICTION, physicsClientId=self.client)
        if mass > 0 and geom == p.GEOM_CYLINDER:
            p.changeDynamics(
                body, -1, rollingFriction=ROLLING_FRICTION, spinningFriction=ROLLING_FRICTION,
                physicsClientId=self.client,
            )  # fmt: skip
        if mass > 0:
            self._never_sleep(body)
        return body

    def _never_sleep(self, body: int) -> None:
        # A body's time at rest accumulates over simulations (restoreState keeps it) and
        # puts it to sleep in a later one: the result would depend on what ran before.
        p.changeDynamics(
            body, -1, activationState=p.ACTIVATION_STATE_DISABLE_SLEEPING,
            physicsClientId=self.client,
        )  # fmt: skip

    def _compound(
        self, parts: list[bodies.Part], color: tuple, drawn: list[bodies.Part] | None = None
    ) -> int:
        c = self.client
        n = len(parts)
        col = p.createCollisionShapeArray(
            [p.GEOM_BOX] * n,
            halfExtents=[list(q.half) for q in parts],
            collisionFramePositions=[list(q.offset) for q in parts],
            physicsClientId=c,
        )
        shown = parts if drawn is None else drawn
        vis = p.createVisualShapeArray(
            [p.GEOM_BOX] * len(shown),
            halfExtents=[list(q.half) for q in shown],
            visualFramePositions=[list(q.offset) for q in shown],
            physicsClientId=c,
        )
        body = p.createMultiBody(0.0, col, vis, useMaximalCoordinates=True, physicsClientId=c)
        p.changeVisualShape(body, -1, rgbaColor=color, physicsClientId=c)
        p.changeDynamics(body, -1, lateralFriction=FRICTION, physicsClientId=c)
        return body

    def _load_model(self, model: UrdfModel, extents: np.ndarray, movable: bool) -> int:
        """A pybullet_data model scaled to the state's extents (its box centred by offsets)."""
        c = self.client
        scale = model.scale_of(extents)
        body = p.loadURDF(
            f"{pybullet_data.getDataPath()}/{model.path}",
            basePosition=PARKED,
            globalScaling=scale,
            useFixedBase=not movable,
            physicsClientId=c,
        )
        tilt = p.getQuaternionFromEuler([*model.rest_tilt, 0.0])
        self._model_frame[body] = (np.asarray(model.center) * scale, tilt)
        if movable:
            # The files' masses and unit inertias differ wildly; every movable is alike here.
            ex, ey, ez = (float(v) for v in extents)
            inertia = [
                MOVABLE_MASS / 12 * (ey * ey + ez * ez),
                MOVABLE_MASS / 12 * (ex * ex + ez * ez),
                MOVABLE_MASS / 12 * (ex * ex + ey * ey),
            ]
            p.changeDynamics(
                body, -1, mass=MOVABLE_MASS, localInertiaDiagonal=inertia, physicsClientId=c
            )
            self._never_sleep(body)
        p.changeDynamics(body, -1, lateralFriction=FRICTION, physicsClientId=c)
        return body

    def _build(self, obj: Object, vec: np.ndarray) -> None:
        spec = spec_of(obj)
        extents = vec[EXTENTS]
        half = tuple(float(v) / 2 for v in extents)
        levels = bodies.levels_of(spec.kind, extents, spec.levels)
        if spec.model is not None:
            body = self._load_model(spec.model, extents, obj.type.is_subtype_of(MOVABLE))
        elif obj.type.is_subtype_of(MOVABLE):
            if spec.kind == bodies.CYLINDER:
                body = self._primitive(
                    p.GEOM_CYLINDER, (half[0], float(extents[2])), spec.color, MOVABLE_MASS
                )
            else:
                body = self._primitive(p.GEOM_BOX, half, spec.color, MOVABLE_MASS)
        elif spec.kind == bodies.ROOM:
            slab = bodies.Part(half, (0.0, 0.0, 0.0))
            walls = bodies.room_walls(extents)
            drawn = bodies.room_walls(extents, bodies.WALL_DRAWN_HEIGHT)
            body = self._compound([slab, *walls], spec.color, [slab, *drawn])
            self.floor_body = body
        else:
            body = self._compound(bodies.parts(spec.kind, extents, levels), spec.color)
        self.set_pose(body, vec[POS], vec[QUAT])
        self.body_of[obj] = body
        panel_parts = bodies.panel_parts(spec.kind, extents, levels, spec.door_bins)
        if panel_parts:
            color = tuple(0.85 * v for v in spec.color[:3]) + (1.0,)
            self.panel_of[obj] = self._compound(panel_parts, color)

    # ----- poses ------------------------------------------------------------------------
    def sync(self, state: State) -> None:
        """Make the world match the state (robot, hand and movables; panels by their flags)."""
        self.load(state)
        token = state_token(state)
        c = self.client
        if self._synced != token:
            p.restoreState(self._pristine, physicsClientId=c)
            for obj, body in self.body_of.items():
                vec = state[obj]
                if obj.type.is_subtype_of(MOVABLE):
                    self.set_pose(body, vec[POS], vec[QUAT])
            for obj, panel in self.panel_of.items():
                vec = state[obj]
                kind = spec_of(obj).kind
                if obj.type.is_subtype_of(CONTAINER) or obj.type.is_subtype_of(LOCKABLE):
                    _, position, quat = panel_world_pose(vec, kind)
                    self.set_pose(panel, position, quat)
            self._synced = token
        else:
            for obj in self._moved:
                vec = state[obj]
                self.set_pose(self.body_of[obj], vec[POS], vec[QUAT])
        self._moved.clear()
        robot = state[ROBOT]
        self.place_robot(float(robot[BASE_X]), float(robot[BASE_Y]), float(robot[BASE_YAW]))
        self.set_pose(self.hand_body, robot[HAND], np.array([0.0, 0.0, 0.0, 1.0]))

    def invalidate(self) -> None:
        """Forget which state the movables match (after simulating)."""
        self._synced = None

    def move(self, obj: Object, position: np.ndarray, quat: np.ndarray) -> None:
        """Teleport a movable for a query; the next `sync` puts it back."""
        self.set_pose(self.body_of[obj], position, quat)
        self._moved.add(obj)

    def set_pose(self, body: int, position: np.ndarray, quat: np.ndarray) -> None:
        """Teleport a body so that its box centre is at `position` (velocities zeroed)."""
        c = self.client
        base = np.asarray(position, dtype=float)
        orientation = [float(v) for v in quat]
        frame = self._model_frame.get(body)
        if frame is not None:
            offset, tilt = frame
            base = base - quat_matrix(np.asarray(orientation)) @ offset
            orientation = list(p.multiplyTransforms((0, 0, 0), orientation, (0, 0, 0), tilt)[1])
        p.resetBasePositionAndOrientation(
            body, [float(v) for v in base], orientation, physicsClientId=c
        )
        p.resetBaseVelocity(body, [0, 0, 0], [0, 0, 0], physicsClientId=c)

    def place_robot(self, x: float, y: float, yaw: float) -> None:
        """Teleport the robot base."""
        self.set_pose(self.robot_body, np.array([x, y, ROBOT_HEIGHT / 2]), yaw_quat(yaw))

    def pose(self, body: int) -> tuple[np.ndarray, np.ndarray]:
        """(box centre, quaternion) of a body, rounded to STATE_DECIMALS."""
        pos, quat = p.getBasePositionAndOrientation(body, physicsClientId=self.client)
        center = np.asarray(pos)
        frame = self._model_frame.get(body)
        if frame is not None:
            offset, tilt = frame
            untilt = p.invertTransform((0, 0, 0), tilt)[1]
            quat = p.multiplyTransforms((0, 0, 0), quat, (0, 0, 0), untilt)[1]
            center = center + quat_matrix(np.asarray(quat)) @ offset
        quat_arr = np.asarray(quat)
        if quat_arr[3] < 0:  # one sign per rotation
            quat_arr = -quat_arr
        return np.round(center, STATE_DECIMALS), np.round(quat_arr, STATE_DECIMALS)

    # ----- queries ----------------------------------------------------------------------
    def collides(self, body: int, ignore: set[int], tol: float = COLLISION_TOL) -> bool:
        """The body penetrates some other body (not in `ignore`) deeper than `tol`."""
        c = self.client
        low, high = p.getAABB(body, physicsClientId=c)
        grow = QUERY_MARGIN
        hits = p.getOverlappingObjects(
            [v - grow for v in low], [v + grow for v in high], physicsClientId=c
        )
        seen: set[int] = set()
        for other, _ in hits or ():
            if other == body or other in ignore or other in seen:
                continue
            seen.add(other)
            for point in p.getClosestPoints(body, other, 0.0, physicsClientId=c):
                if point[8] < -tol:
                    return True
        return False

    def penetration(self, body: int, other: int) -> float:
        """How deep two bodies interpenetrate (0 when apart or touching)."""
        points = p.getClosestPoints(body, other, 0.0, physicsClientId=self.client)
        return max([0.0] + [-float(point[8]) for point in points])

    def sweep_collides(
        self,
        moves: list[tuple[int, np.ndarray, np.ndarray]],
        path: np.ndarray,
        ignore: set[int],
    ) -> bool:
        """Bodies (body, start position, quaternion) translated together along `path` (3) in
        steps of at most SWEEP_STEP collide with a body outside `ignore` and the moved ones.

        The start poses themselves are not checked (the caller checks them, or they touch
        the support they leave). Only bodies overlapping the box around the whole sweep are
        queried, once found.
        """
        c = self.client
        moved = {body for body, _, _ in moves}
        candidates: dict[int, set[int]] = {}
        for body, start, quat in moves:
            self.set_pose(body, start + path, quat)
            low_end, high_end = p.getAABB(body, physicsClientId=c)
            self.set_pose(body, start, quat)
            low_start, high_start = p.getAABB(body, physicsClientId=c)
            low = np.minimum(low_start, low_end) - QUERY_MARGIN
            high = np.maximum(high_start, high_end) + QUERY_MARGIN
            hits = p.getOverlappingObjects(low.tolist(), high.tolist(), physicsClientId=c)
            candidates[body] = {o for o, _ in hits or ()} - moved - ignore
        if not any(candidates.values()):
            return False
        length = float(np.linalg.norm(path))
        steps = max(1, math.ceil(length / SWEEP_STEP))
        for k in range(1, steps + 1):
            for body, start, quat in moves:
                self.set_pose(body, start + path * (k / steps), quat)
            for body, others in candidates.items():
                for other in others:
                    for point in p.getClosestPoints(body, other, 0.0, physicsClientId=c):
                        if point[8] < -COLLISION_TOL:
                            return True
        return False

    def segment_blocked(self, start: np.ndarray, end: np.ndarray, ignore: set[int]) -> bool:
        """The segment from `start` to `end` passes through a body outside `ignore`."""
        c = self.client
        origin = np.asarray(start, dtype=float)
        end = np.asarray(end, dtype=float)
        for _ in range(8):  # each ignored body crossed costs one more ray
            hit = p.rayTest(origin.tolist(), end.tolist(), physicsClientId=c)[0]
            if hit[0] < 0:
                return False
            if hit[0] not in ignore:
                return True
            direction = end - origin
            length = float(np.linalg.norm(direction))
            advance = float(hit[2]) * length + RAY_SKIP
            if advance >= length:
                return False
            origin = origin + direction / length * advance
        return True

    def clear_contacts(self, movables: list[int]) -> None:
        """Forget the contacts cached from earlier simulations: restoreState resets poses
        and velocities, not the broadphase's pairs and their contact manifolds, whose warm
        start changes the next simulation. Every movable is moved away, alone, for one
        collision pass (which drops its pairs), and put back."""
        c = self.client
        poses = [p.getBasePositionAndOrientation(b, physicsClientId=c) for b in movables]
        for k, body in enumerate(movables):
            far = [PARKED[0] + CLEAR_SPACING * (k + 1), PARKED[1], PARKED[2]]
            p.resetBasePositionAndOrientation(body, far, [0, 0, 0, 1], physicsClientId=c)
        p.performCollisionDetection(physicsClientId=c)
        for body, (position, orientation) in zip(movables, poses, strict=True):
            p.resetBasePositionAndOrientation(body, position, orientation, physicsClientId=c)

    def support_margin(self, body: int) -> float:
        """How far (m) the body's centre of mass lies inside the convex hull, seen from
        above, of its support points (negative outside; -inf when they span no area)."""
        return hull_margin(self._contact_points(body) + self._probe_support(body), self._com(body))

    def drop_height(self, body: int) -> float:
        """How far the body's box bottom lies over the first body under its centre (inf:
        none within 2 m)."""
        c = self.client
        low, high = p.getAABB(body, physicsClientId=c)
        x, y = (low[0] + high[0]) / 2, (low[1] + high[1]) / 2
        start = low[2] - RAY_SKIP
        hit = p.rayTest([x, y, start], [x, y, start - 2.0], physicsClientId=c)[0]
        return math.inf if hit[0] < 0 else float(low[2] - hit[3][2])

    def supported(self, body: int) -> bool:
        """`support_margin` at least SUPPORT_MARGIN; the grid's rays (0.25 ms) are cast only
        when the contact points alone fall short."""
        com = self._com(body)
        contacts = self._contact_points(body)
        if hull_margin(contacts, com) >= SUPPORT_MARGIN:
            return True
        return hull_margin(contacts + self._probe_support(body), com) >= SUPPORT_MARGIN

    def _com(self, body: int) -> tuple[float, float]:
        position = p.getBasePositionAndOrientation(body, physicsClientId=self.client)[0]
        return position[0], position[1]

    def _contact_points(self, body: int) -> list[tuple[float, float]]:
        return [
            (point[5][0], point[5][1])
            for point in p.getContactPoints(bodyA=body, physicsClientId=self.client)
            if point[8] <= SUPPORT_CONTACT_DISTANCE
        ]

    def _probe_support(self, body: int) -> list[tuple[float, float]]:
        """Points of a grid over the body's box where another body lies at most SUPPORT_GAP
        under the body. Along each vertical (rays from inside a body do not hit it): down
        from above, the body's top; on down from inside it, the surface under it; up from
        inside that surface, the body's underside."""
        c = self.client
        low, high = p.getAABB(body, physicsClientId=c)
        n = SUPPORT_GRID
        xs = [low[0] + (high[0] - low[0]) * (i + 0.5) / n for i in range(n)]
        ys = [low[1] + (high[1] - low[1]) * (j + 0.5) / n for j in range(n)]
        grid = [(x, y) for x in xs for y in ys]
        top, bottom = high[2] + SUPPORT_GAP, low[2] - SUPPORT_GAP
        hits = p.rayTestBatch(
            [[x, y, top] for x, y in grid], [[x, y, bottom] for x, y in grid], physicsClientId=c
        )
        tops = [(x, y, h[3][2]) for (x, y), h in zip(grid, hits, strict=True) if h[0] == body]
        if not tops:
            return []
        hits = p.rayTestBatch(
            [[x, y, z - SUPPORT_RAY_INSET] for x, y, z in tops],
            [[x, y, bottom] for x, y, _ in tops],
            physicsClientId=c,
        )
        under = [
            (x, y, z, h[3][2])
            for (x, y, z), h in zip(tops, hits, strict=True)
            if h[0] >= 0 and h[0] != body
        ]
        if not under:
            return []
        hits = p.rayTestBatch(
            [[x, y, floor - SUPPORT_RAY_INSET] for x, y, _, floor in under],
            [[x, y, z] for x, y, z, _ in under],
            physicsClientId=c,
        )
        # No hit: the ray started inside the body too, which then presses into the surface.
        return [
            (x, y)
            for (x, y, _, floor), h in zip(under, hits, strict=True)
            if h[0] < 0 or (h[0] == body and h[3][2] - floor <= SUPPORT_GAP)
        ]

    def settle(self, max_steps: int, watched: list[int], supported: tuple[int, ...] = ()) -> bool:
        """Park the hand and simulate until the watched bodies stay at rest.

        At rest: every watched body's linear speed below REST_SPEED and angular speed below
        REST_SPIN for REST_STEPS consecutive steps, and every body of `supported` (the
        released one) supported: its `support_margin` at least SUPPORT_MARGIN. False when
        not at rest by `max_steps`. `watched` must hold every movable (their cached contacts
        are cleared first).
        """
        c = self.client
        self.set_pose(self.hand_body, np.array(PARKED), np.array([0.0, 0.0, 0.0, 1.0]))
        self.clear_contacts(watched)
        calm = 0
        at_rest = False
        unsupported_at: list | None = None  # the poses of the last unsupported verdict
        self.settled_steps = max_steps
        for step in range(max_steps):
            p.stepSimulation(physicsClientId=c)
            moving = False
            for body in watched:
                linear, angular = p.getBaseVelocity(body, physicsClientId=c)
                if _norm(linear) >= REST_SPEED or _norm(angular) >= REST_SPIN:
                    moving = True
                    break
            calm = 0 if moving else calm + 1
            if calm >= REST_STEPS:
                poses = [p.getBasePositionAndOrientation(b, physicsClientId=c) for b in supported]
                # The verdict is a function of the poses: checked again once they move.
                if unsupported_at is None or not _same_poses(poses, unsupported_at):
                    if all(self.supported(body) for body in supported):
                        at_rest = True
                        self.settled_steps = step + 1
                        break
                    unsupported_at = poses
                calm = 0  # calm but unsupported: simulated on, checked again when calm
        self.invalidate()
        return at_rest

    def free_drift(self, watched: list[int], steps: int, movables: list[int]) -> float:
        """Largest displacement of a watched body's box centre while the world simulates
        `steps` steps with the hand parked (checked every DRIFT_EVERY steps and at the end);
        `movables`: every movable (their cached contacts are cleared first)."""
        self.set_pose(self.hand_body, np.array(PARKED), np.array([0.0, 0.0, 0.0, 1.0]))
        self.clear_contacts(movables)
        start = {body: self.pose(body)[0] for body in watched}
        drift = 0.0
        for k in range(1, steps + 1):
            p.stepSimulation(physicsClientId=self.client)
            if k % DRIFT_EVERY == 0 or k == steps:
                for body in watched:
                    moved = float(np.linalg.norm(self.pose(body)[0] - start[body]))
                    drift = max(drift, moved)
        self.invalidate()
        return drift


def hull_margin(points: list, query) -> float:
    """Signed distance of a 2D point inside the convex hull of `points` (negative outside;
    -inf when the points span no area)."""
    hull = _convex_hull(points)
    if len(hull) < 3:
        return -math.inf
    qx, qy = float(query[0]), float(query[1])
    margin = math.inf
    for (ax, ay), (bx, by) in zip(hull, hull[1:] + hull[:1], strict=True):
        ex, ey = bx - ax, by - ay
        # The hull runs counter-clockwise: the interior is left of every edge.
        margin = min(margin, (ex * (qy - ay) - ey * (qx - ax)) / math.hypot(ex, ey))
    return margin


def _convex_hull(points: list) -> list[tuple[float, float]]:
    """Counter-clockwise convex hull (monotone chain) of 2D points, collinear ones dropped;
    points closer than HULL_RESOLUTION count as one."""
    unique = sorted(
        {(round(float(x) / HULL_RESOLUTION), round(float(y) / HULL_RESOLUTION)) for x, y in points}
    )
    pts = [(x * HULL_RESOLUTION, y * HULL_RESOLUTION) for x, y in unique]
    if len(pts) < 3:
        return pts

    def turn(o, a, b) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[tuple[float, float]] = []
    for point in pts:
        while len(lower) >= 2 and turn(lower[-2], lower[-1], point) <= 0:
            lower.pop()
        lower.append(point)
    upper: list[tuple[float, float]] = []
    for point in reversed(pts):
        while len(upper) >= 2 and turn(upper[-2], upper[-1], point) <= 0:
            upper.pop()
        upper.append(point)
    return lower[:-1] + upper[:-1]


def _same_poses(poses: list, others: list) -> bool:
    """Poses (position, quaternion) that differ by less than SAME_POSE in every entry."""
    return all(
        max(abs(a - b) for a, b in zip((*pa, *qa), (*pb, *qb), strict=True)) < SAME_POSE
        for (pa, qa), (pb, qb) in zip(poses, others, strict=True)
    )


def _norm(vector: tuple[float, float, float]) -> float:
    return math.sqrt(vector[0] * vector[0] + vector[1] * vector[1] + vector[2] * vector[2])

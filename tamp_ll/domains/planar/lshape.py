"""lshape (paper Fig. 3): place a square block, then a long bar, into an L-shaped container.

Objects are placed directly at a chosen 2D position (no robot). The L is a long arm (along the
container's local y, at its -x side) and a short arm (along local x, at its -y side) of equal
thickness. The block fits in either arm; the bar is longer than the arm thickness, so it fits
only in the long arm, and only where the block leaves a long enough free stretch: valid and
successful placements of the block are different sets.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence

import numpy as np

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
from tamp_ll.domains.planar import geometry as geo
from tamp_ll.domains.planar.world import (
    CONTAINER,
    HELD,
    IN,
    MOVABLE,
    ON_FLOOR,
    RECT_FEATURES,
    YAW,
    L,
    PlanarDomain,
    W,
    as_range,
    corners_of,
)

LSHAPE_FEATURES = (*RECT_FEATURES, "thickness")  # bounding box plus the arms' thickness
THICKNESS = len(RECT_FEATURES)

LSHAPE_BLOCK = Type("lshape_block", RECT_FEATURES, MOVABLE)
LSHAPE_BAR = Type("lshape_bar", RECT_FEATURES, MOVABLE)
LSHAPE_CONTAINER = Type("lshape_container", LSHAPE_FEATURES, CONTAINER)

# True once every block is in the container: the bar is placed second.
FIRST_PLACED = Predicate("FirstPlaced", ())

# Target centre, normalized over the container's bounding box (0, 0 = its -x, -y corner).
PLACE_AT = Controller("PlaceAt", ("u", "v"), (0.0, 0.0), (1.0, 1.0))

# An arm: centre in the container's frame, extent along local x, extent along local y.
Arm = tuple[np.ndarray, float, float]
INSIDE_TOL = 1e-9
FLOOR_GAP = 0.5  # initial clearance of the block and the bar from the container and each other


def _place_operator(name: str, type_: Type, first: bool) -> Operator:
    o, c = Variable("o", type_), Variable("c", LSHAPE_CONTAINER)
    before = set() if first else {LiftedAtom(FIRST_PLACED, ())}
    after = {LiftedAtom(FIRST_PLACED, ())} if first else set()
    return Operator(
        name,
        (o, c),
        frozenset({LiftedAtom(ON_FLOOR, (o,)), *before}),
        frozenset({LiftedAtom(IN, (o, c)), *after}),
        frozenset({LiftedAtom(ON_FLOOR, (o,))}),
        PLACE_AT,
    )


PLACE_BLOCK_OP = _place_operator("PlaceBlock", LSHAPE_BLOCK, first=True)
PLACE_BAR_OP = _place_operator("PlaceBar", LSHAPE_BAR, first=False)


def arms(container_vec: np.ndarray) -> tuple[Arm, Arm]:
    """(long arm, short arm) of an L container, in its frame."""
    w, l, t = float(container_vec[W]), float(container_vec[L]), float(container_vec[THICKNESS])
    long_arm = (np.array([-w / 2 + t / 2, 0.0]), t, l)
    short_arm = (np.array([0.0, -l / 2 + t / 2]), w, t)
    return long_arm, short_arm


def outline_local(container_vec: np.ndarray) -> np.ndarray:
    """The L's six corners (counter-clockwise) in the container's frame."""
    w, l, t = float(container_vec[W]), float(container_vec[L]), float(container_vec[THICKNESS])
    x0, y0 = -w / 2, -l / 2
    return np.array(
        [[x0, y0], [-x0, y0], [-x0, y0 + t], [x0 + t, y0 + t], [x0 + t, -y0], [x0, -y0]]
    )


def fits_in_arm(center: np.ndarray, w: float, l: float, arm: Arm) -> bool:
    """An axis-aligned w x l rectangle centred at `center` lies inside the arm (closed)."""
    arm_center, arm_w, arm_l = arm
    return bool(
        abs(center[0] - arm_center[0]) <= (arm_w - w) / 2 + INSIDE_TOL
        and abs(center[1] - arm_center[1]) <= (arm_l - l) / 2 + INSIDE_TOL
    )


def free_center_exists(
    box: tuple[float, float, float, float], blocked: Sequence[tuple[float, float, float, float]]
) -> bool:
    """Some point of the closed box (x0, x1, y0, y1) lies in none of the open `blocked` boxes.

    Exact: if a free point exists, one exists at a pair of the boxes' edge coordinates.
    """
    x0, x1, y0, y1 = box
    if x0 > x1 or y0 > y1:
        return False
    xs = sorted({x0, x1, *(min(max(v, x0), x1) for b in blocked for v in b[:2])})
    ys = sorted({y0, y1, *(min(max(v, y0), y1) for b in blocked for v in b[2:])})
    return any(
        not any(bx0 < x < bx1 and by0 < y < by1 for bx0, bx1, by0, by1 in blocked)
        for x, y in itertools.product(xs, ys)
    )


class LShapeDomain(PlanarDomain):
    """A block, then a bar, into an L-shaped container by choosing each one's position."""

    name = "lshape"
    sampler_namespace = "lshape"
    object_types = (LSHAPE_BLOCK, LSHAPE_BAR)
    container_types = (LSHAPE_CONTAINER,)

    def __init__(
        self,
        container_width: Sequence[float],
        container_length: Sequence[float],
        thickness: Sequence[float],
        block_size: Sequence[float],
        bar_width: Sequence[float],
        bar_length: Sequence[float],
    ) -> None:
        super().__init__()
        self.container_width = as_range(container_width, "container_width")
        self.container_length = as_range(container_length, "container_length")
        self.thickness = as_range(thickness, "thickness")
        self.block_size = as_range(block_size, "block_size")
        self.bar_width = as_range(bar_width, "bar_width")
        self.bar_length = as_range(bar_length, "bar_length")
        if self.bar_width.high >= self.thickness.low or self.bar_length.low <= self.thickness.high:
            raise ValueError("lshape: the bar must fit the long arm and not the short one")

    # ----- symbolic model -------------------------------------------------------------
    @property
    def predicates(self) -> tuple[Predicate, ...]:
        """In, OnFloor and FirstPlaced."""
        return (IN, ON_FLOOR, FIRST_PLACED)

    @property
    def operators(self) -> tuple[Operator, ...]:
        """PlaceBlock, then PlaceBar (both the PlaceAt controller)."""
        return (PLACE_BLOCK_OP, PLACE_BAR_OP)

    def contains(self, state: State, obj: Object, container: Object) -> bool:
        """In(obj, L): aligned with the container and wholly inside one of its arms."""
        cvec, vec = state[container], state[obj]
        if abs(geo.wrap_angle(float(vec[YAW] - cvec[YAW]))) > INSIDE_TOL:
            return False
        center = geo.to_frame(vec[:2], cvec[:2], float(cvec[YAW]))
        return any(fits_in_arm(center, float(vec[W]), float(vec[L]), a) for a in arms(cvec))

    def abstract(self, state: State) -> frozenset[GroundAtom]:
        """In / OnFloor per object, FirstPlaced once every block is in a container."""
        atoms: set[GroundAtom] = set()
        containers = state.objects_of_type(CONTAINER)
        for obj in state.objects_of_type(MOVABLE):
            inside = [c for c in containers if self.contains(state, obj, c)]
            atoms.update(GroundAtom(IN, (obj, c)) for c in inside)
            if not inside:
                atoms.add(GroundAtom(ON_FLOOR, (obj,)))
        blocks = state.objects_of_type(LSHAPE_BLOCK)
        if all(GroundAtom(ON_FLOOR, (b,)) not in atoms for b in blocks):
            atoms.add(GroundAtom(FIRST_PLACED, ()))
        return frozenset(atoms)

    # ----- simulation -----------------------------------------------------------------
    @staticmethod
    def target_local(container_vec: np.ndarray, params: np.ndarray) -> np.ndarray:
        """PlaceAt's target centre in the container's frame."""
        u, v = float(params[0]), float(params[1])
        return np.array([(u - 0.5) * container_vec[W], (v - 0.5) * container_vec[L]])

    def step(self, state: State, ground_op: GroundOperator, params: np.ndarray) -> State | None:
        """PlaceAt: put the object at the target, aligned; None if outside the L or colliding."""
        obj, container = ground_op.objects
        cvec = state[container]
        if self.contains(state, obj, container):
            return None  # already placed
        moved = state[obj].copy()
        moved[:2] = geo.from_frame(self.target_local(cvec, params), cvec[:2], float(cvec[YAW]))
        moved[YAW], moved[HELD] = cvec[YAW], 0.0
        after = state.with_updates({obj: moved})
        if not self.contains(after, obj, container):
            return None
        corners = corners_of(moved)
        for other in state.objects_of_type(MOVABLE):
            if other != obj and geo.polygons_overlap(corners, corners_of(state[other])):
                return None
        return after

    # ----- learning interface ---------------------------------------------------------
    def features(self, state: State, objects: Sequence[Object]) -> np.ndarray:
        """The operator objects' features (there is no robot)."""
        return np.concatenate([state[o] for o in objects])

    def aux_signals(
        self, state: State, ground_op: GroundOperator, params: np.ndarray
    ) -> np.ndarray:
        """Placed centre in the world frame (2) and in the container's frame (2)."""
        cvec = state[ground_op.objects[1]]
        local = self.target_local(cvec, PLACE_AT.clip(params))
        return np.concatenate([geo.from_frame(local, cvec[:2], float(cvec[YAW])), local])

    # ----- visualized step ------------------------------------------------------------
    def visualized_step(self, task: Task) -> GroundOperator:
        """PlaceBlock(block, L): the first placement, the step the figure shows."""
        init = task.init
        return PLACE_BLOCK_OP.ground(
            [init.objects_of_type(LSHAPE_BLOCK)[0], init.objects_of_type(LSHAPE_CONTAINER)[0]]
        )

    def label(self, task: Task, params: np.ndarray) -> tuple[bool, bool]:
        """(valid, success) of the block's placement; success is decided exactly."""
        place = self.visualized_step(task)
        after = self.step(task.init, place, PLACE_AT.clip(params))
        if after is None or not place.add_effects <= self.abstract(after):
            return False, False
        bar = after.objects_of_type(LSHAPE_BAR)[0]
        return True, self.placement_exists(after, bar, place.objects[1])

    def placement_exists(self, state: State, obj: Object, container: Object) -> bool:
        """Some PlaceAt params put `obj` in the container without touching the others."""
        cvec = state[container]
        w, l = float(state[obj][W]), float(state[obj][L])
        blocked = []
        for other in state.objects_of_type(MOVABLE):
            if other == obj or not self.contains(state, other, container):
                continue  # objects outside the container are far from it
            center = geo.to_frame(state[other][:2], cvec[:2], float(cvec[YAW]))
            half_w, half_l = (w + state[other][W]) / 2, (l + state[other][L]) / 2
            blocked.append(
                (center[0] - half_w, center[0] + half_w, center[1] - half_l, center[1] + half_l)
            )
        for arm_center, arm_w, arm_l in arms(cvec):
            half_w, half_l = (arm_w - w) / 2, (arm_l - l) / 2
            box = (
                arm_center[0] - half_w,
                arm_center[0] + half_w,
                arm_center[1] - half_l,
                arm_center[1] + half_l,
            )
            if free_center_exists(box, blocked):
                return True
        return False

    # ----- problems and rendering -----------------------------------------------------
    def generate(self, rng: np.random.Generator) -> Task | None:
        """L container (yaw 0) somewhere in the room, block and bar on the floor beside it."""
        w, l = self.container_width.sample(rng), self.container_length.sample(rng)
        container_vec = self.place_rect(rng, w, l, [], yaw=0.0)
        if container_vec is None:
            return None
        container_vec = np.append(container_vec, self.thickness.sample(rng))
        occupied = [corners_of(container_vec)]
        side = self.block_size.sample(rng)
        bar_w, bar_l = self.bar_width.sample(rng), self.bar_length.sample(rng)
        container = Object("lshape", LSHAPE_CONTAINER)
        data = {container: container_vec}
        for obj, (ow, ol) in (
            (Object("block", LSHAPE_BLOCK), (side, side)),
            (Object("bar", LSHAPE_BAR), (bar_w, bar_l)),
        ):
            vec = self.place_rect(rng, ow, ol, occupied, yaw=0.0, gap=FLOOR_GAP)
            if vec is None:
                return None
            data[obj] = vec
            occupied.append(corners_of(vec))
        goal = frozenset(GroundAtom(IN, (o, container)) for o in data if o != container)
        return Task(State(data), goal, self.name)

    def outline(self, state: State, obj: Object) -> np.ndarray:
        """The container is drawn as its L."""
        vec = state[obj]
        if not obj.type.is_subtype_of(LSHAPE_CONTAINER):
            return super().outline(state, obj)
        corners = outline_local(vec)
        return np.array([geo.from_frame(c, vec[:2], float(vec[YAW])) for c in corners])

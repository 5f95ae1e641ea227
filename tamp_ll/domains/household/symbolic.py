"""The household symbolic model: controller parameter spaces, predicates, operators and the
abstraction of a state into atoms (docs/household.md, "Predicates").

Every family shares them, so a generic sampler per controller pools across families.
"""

from __future__ import annotations

import math

from tamp_ll.core.structs import (
    Controller,
    GroundAtom,
    LiftedAtom,
    Object,
    Operator,
    Predicate,
    State,
    Variable,
)
from tamp_ll.domains.household import bodies
from tamp_ll.domains.household import geometry as geo
from tamp_ll.domains.household.catalog import (
    CONTAINER,
    DUSTY_IDX,
    ENTITY,
    EXTENTS,
    FLOOR,
    FURNITURE,
    HAND_EMPTY,
    HELD_IDX,
    LOCKABLE,
    LOCKED_IDX,
    MOVABLE,
    OPEN_IDX,
    POS,
    RAG,
    ROBOT,
    spec_of,
)
from tamp_ll.domains.household.kinematics import (
    REACHABLE_DISTANCE,
    TARGET_FRAME_NAV_PARAMS,
    local_corners,
    reach_distance,
)

# The controllers' parameter spaces (docs/household.md, "Controllers").
GRASP_OFFSET_HIGH = (0.2, 0.2, 0.2)  # Grasp: U[-.2,.2]^2 x U[0,.2] (hand-crafted too)
PLACE_OFFSET_BOUND = (2.0, 2.0, 1.0)  # Place* boxes: release offset from the target centre

NAVIGATE = Controller("NavigateTo", ("dx", "dy"), (-2.0, -2.0), (2.0, 2.0))
# NavigateTo under `features=scene`: (distance, bearing) in the target's frame
# (kinematics.py: TARGET_FRAME_NAV_PARAMS), distances up to the world box's half-width (the
# hand-crafted sampler's farthest draw).
NAVIGATE_TARGET_FRAME = Controller(
    "NavigateTo", TARGET_FRAME_NAV_PARAMS, (0.0, -math.pi), (2.0, math.pi)
)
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

# ----- predicates ------------------------------------------------------------------------
HAND_EMPTY_P = Predicate("HandEmpty", ())
HOLDING = Predicate("Holding", (MOVABLE,))
REACHABLE = Predicate("Reachable", (ENTITY,))
# Always true in the abstraction. NavigateTo deletes it and every operator that consumes a
# Reachable atom restores it, so no two moves follow each other and no Reachable atom
# outlives the move that made it (docs/household.md, "Predicates").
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


def _operators(navigate: Controller) -> tuple[Operator, ...]:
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
        Operator("NavigateTo", (t,), _atoms(nav), _atoms((REACHABLE, (t,))), _atoms(nav), navigate),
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


OPERATORS = _operators(NAVIGATE)
# The same operators with NavigateTo's params in the target's frame (`features=scene`).
TARGET_FRAME_OPERATORS = _operators(NAVIGATE_TARGET_FRAME)


# ----- relations ---------------------------------------------------------------------------
def reachable(state: State, obj: Object) -> bool:
    """Reachable(obj): its box (a lockable's handle or latch) near the shoulder."""
    return reach_distance(state[ROBOT], obj, state[obj]) <= REACHABLE_DISTANCE


def on_top(state: State, obj: Object, target: Object) -> bool:
    """OnTop(obj, target): resting on one of the target's support faces."""
    tvec = state[target]
    spec = spec_of(target)
    levels = bodies.levels_of(spec.kind, tvec[EXTENTS], spec.levels)
    faces = bodies.support_faces(spec.kind, tvec[EXTENTS], levels)
    if not faces:
        return False
    local = local_corners(state, obj, target)
    return any(geo.on_face(local, face) for face in faces)


def inside(state: State, obj: Object, container: Object) -> bool:
    """Inside(obj, container): within the container's interior."""
    region = bodies.interior(spec_of(container).kind, state[container][EXTENTS])
    if region is None:
        return False
    return geo.in_region(local_corners(state, obj, container), region)


def under(state: State, obj: Object, target: Object) -> bool:
    """Under(obj, target): on the floor beneath the target's underside."""
    tvec = state[target]
    height = bodies.clearance(spec_of(target).kind, tvec[EXTENTS])
    local = local_corners(state, obj, target)
    local[:, 2] += float(tvec[POS][2])  # measure heights from the floor
    return geo.under(local, tvec[EXTENTS] / 2, height)


def next_to(state: State, obj: Object, target: Object) -> bool:
    """NextTo(obj, target): beside the target's footprint, at overlapping heights."""
    return geo.next_to(local_corners(state, obj, target), state[target][EXTENTS] / 2)


def placement_holds(state: State, name: str, objs: tuple[Object, ...]) -> bool:
    """The relation a Place* controller promises holds in the settled state."""
    obj, target = objs[0], objs[1]
    if name == PLACE_ON_TOP.name:
        return on_top(state, obj, target)
    if name == PLACE_INSIDE.name:
        return inside(state, obj, target)
    if name == PLACE_UNDER.name:
        return under(state, obj, target)
    return next_to(state, obj, target) and on_top(state, obj, objs[2])


# ----- abstraction ------------------------------------------------------------------------
ATOMS_CACHE = "household_atoms"  # state.cache key of a state's atoms


def abstract(state: State) -> frozenset[GroundAtom]:
    """Atoms of a state (cached on it)."""
    cached = state.cache.get(ATOMS_CACHE)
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
        if obj.type != FLOOR and reachable(state, obj):
            atoms.add(GroundAtom(REACHABLE, (obj,)))
        if obj.type.is_subtype_of(CONTAINER) or obj.type.is_subtype_of(LOCKABLE):
            atoms.add(GroundAtom(IS_OPEN if vec[OPEN_IDX] > 0.5 else IS_CLOSED, (obj,)))
        if obj.type.is_subtype_of(LOCKABLE):
            atoms.add(GroundAtom(LOCKED if vec[LOCKED_IDX] > 0.5 else UNLOCKED, (obj,)))
        if obj.type.is_subtype_of(FURNITURE) and obj.type != FLOOR:
            atoms.add(GroundAtom(DUSTY if vec[DUSTY_IDX] > 0.5 else POLISHED, (obj,)))
        if obj.type.is_subtype_of(MOVABLE):
            atoms.update(_placement_atoms(state, obj, statics))
        elif obj.type != FLOOR:
            atoms.update(
                GroundAtom(SUPPORTS, (base, obj))
                for base in statics
                if base.type.is_subtype_of(FURNITURE)
                and base.type != FLOOR
                and base != obj
                and on_top(state, obj, base)
            )
    result = frozenset(atoms)
    state.cache[ATOMS_CACHE] = result
    return result


def _placement_atoms(state: State, obj: Object, statics: list[Object]) -> set[GroundAtom]:
    containers = [c for c in statics if c.type.is_subtype_of(CONTAINER) and inside(state, obj, c)]
    atoms = {GroundAtom(INSIDE, (obj, c)) for c in containers}
    for target in statics:
        # Something inside a container rests in it, not on what the container stands on
        # (a shoe on a suitcase's thin bottom is not OnTop of the floor), so it is taken
        # out with GraspFromContainer, which needs the container open.
        if target.type.is_subtype_of(FURNITURE) and not containers:
            if on_top(state, obj, target):
                atoms.add(GroundAtom(ON_TOP, (obj, target)))
            if target.type != FLOOR and under(state, obj, target):
                atoms.add(GroundAtom(UNDER, (obj, target)))
        if target.type != FLOOR and next_to(state, obj, target):
            atoms.add(GroundAtom(NEXT_TO, (obj, target)))
    return atoms

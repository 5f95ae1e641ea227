"""The planar symbolic model: predicates, the NavigateTo / Pick / Place operators and the
abstraction of a state into atoms (a domain's `contains` decides In)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from tamp_ll.core.structs import GroundAtom, LiftedAtom, Operator, Predicate, State, Variable
from tamp_ll.domains.planar import geometry as geo
from tamp_ll.domains.planar.collision import CollisionWorld
from tamp_ll.domains.planar.types import (
    CONTAINER,
    ENTITY,
    HAND_EMPTY_IDX,
    HELD,
    MOVABLE,
    NAVIGATE,
    PICK,
    PLACE,
    ROBOT,
)

if TYPE_CHECKING:
    from tamp_ll.domains.planar.world import PlanarDomain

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
PREDICATES = (HAND_EMPTY, HOLDING, REACHABLE, IN, ON_FLOOR, CAN_NAVIGATE)


def abstract(domain: PlanarDomain, state: State) -> frozenset[GroundAtom]:
    """HandEmpty, Holding, Reachable (the fully extended gripper meets it), In, OnFloor."""
    robot = state[ROBOT]
    atoms: set[GroundAtom] = {GroundAtom(CAN_NAVIGATE, ())}
    if robot[HAND_EMPTY_IDX] > 0.5:
        atoms.add(GroundAtom(HAND_EMPTY, ()))
    rx, ry, ryaw = float(robot[0]), float(robot[1]), float(robot[2])
    world = CollisionWorld.of(state)
    reach = world.segment_hits(geo.gripper_base(rx, ry, ryaw), geo.gripper_tip(rx, ry, ryaw, 1.0))
    atoms.update(GroundAtom(REACHABLE, (o,)) for o in reach)
    containers = state.objects_of_type(CONTAINER)
    for obj in state.objects_of_type(MOVABLE):
        if state[obj][HELD] > 0.5:
            atoms.add(GroundAtom(HOLDING, (obj,)))
            continue
        inside = [c for c in containers if domain.contains(state, obj, c)]
        atoms.update(GroundAtom(IN, (obj, c)) for c in inside)
        if not inside:
            atoms.add(GroundAtom(ON_FLOOR, (obj,)))
    return frozenset(atoms)

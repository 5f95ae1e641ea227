"""Symbolic and continuous structs and the Domain / Sampler interfaces."""

from tamp_ll.core.interfaces import Domain, PlanStep, Sampler
from tamp_ll.core.structs import (
    Controller,
    GroundAtom,
    GroundOperator,
    LiftedAtom,
    Object,
    Operator,
    Predicate,
    Skeleton,
    State,
    Task,
    Type,
    Variable,
    ground_all,
)

__all__ = [
    "Controller",
    "Domain",
    "GroundAtom",
    "GroundOperator",
    "LiftedAtom",
    "Object",
    "Operator",
    "PlanStep",
    "Predicate",
    "Sampler",
    "Skeleton",
    "State",
    "Task",
    "Type",
    "Variable",
    "ground_all",
]

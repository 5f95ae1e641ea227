"""Symbolic and continuous structs shared by every domain, planner and sampler."""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from itertools import product
from typing import Any

import numpy as np


@dataclass(frozen=True, order=True)
class Type:
    """An object type; `parent` gives the PDDL type hierarchy (None means `object`)."""

    name: str
    feature_names: tuple[str, ...] = field(default=(), compare=False)
    parent: Type | None = field(default=None, compare=False)

    def is_subtype_of(self, other: Type) -> bool:
        """True if this type equals `other` or descends from it."""
        node: Type | None = self
        while node is not None:
            if node.name == other.name:
                return True
            node = node.parent
        return False

    @property
    def dim(self) -> int:
        """Number of continuous features of an object of this type."""
        return len(self.feature_names)


@dataclass(frozen=True, order=True)
class Object:
    """A named, typed object of a problem."""

    name: str
    type: Type

    def __str__(self) -> str:
        return self.name


@dataclass(frozen=True, order=True)
class Variable:
    """A typed placeholder in a lifted operator (`?o - book`)."""

    name: str
    type: Type


@dataclass(frozen=True, order=True)
class Predicate:
    """A named relation over typed arguments."""

    name: str
    types: tuple[Type, ...]

    @property
    def arity(self) -> int:
        """Number of arguments."""
        return len(self.types)


@dataclass(frozen=True, order=True)
class GroundAtom:
    """A predicate applied to objects."""

    predicate: Predicate
    objects: tuple[Object, ...]

    def __str__(self) -> str:
        return f"{self.predicate.name}({','.join(o.name for o in self.objects)})"


@dataclass(frozen=True, order=True)
class LiftedAtom:
    """A predicate applied to operator variables."""

    predicate: Predicate
    variables: tuple[Variable, ...]

    def ground(self, binding: Mapping[Variable, Object]) -> GroundAtom:
        """Substitute objects for variables."""
        return GroundAtom(self.predicate, tuple(binding[v] for v in self.variables))


@dataclass(frozen=True)
class Controller:
    """A parameterized controller with a box of continuous parameters."""

    name: str
    param_names: tuple[str, ...]
    low: tuple[float, ...]
    high: tuple[float, ...]

    def __post_init__(self) -> None:
        if not len(self.param_names) == len(self.low) == len(self.high):
            raise ValueError(f"controller {self.name}: box dimensions disagree")
        if any(lo >= hi for lo, hi in zip(self.low, self.high, strict=True)):
            raise ValueError(f"controller {self.name}: empty parameter box")

    @property
    def dim(self) -> int:
        """Number of continuous parameters."""
        return len(self.param_names)

    @cached_property
    def low_array(self) -> np.ndarray:
        """Lower corner of the parameter box."""
        return np.asarray(self.low, dtype=float)

    @cached_property
    def high_array(self) -> np.ndarray:
        """Upper corner of the parameter box."""
        return np.asarray(self.high, dtype=float)

    def clip(self, params: np.ndarray) -> np.ndarray:
        """Clip params into the box (done before every simulation)."""
        return np.clip(np.asarray(params, dtype=float), self.low_array, self.high_array)

    def in_box(self, params: np.ndarray) -> bool:
        """True if params lie inside the box."""
        params = np.asarray(params, dtype=float)
        return bool(np.all(params >= self.low_array) and np.all(params <= self.high_array))


@dataclass(frozen=True)
class Operator:
    """A lifted operator whose parameters are exactly its controller's objects."""

    name: str
    parameters: tuple[Variable, ...]
    preconditions: frozenset[LiftedAtom]
    add_effects: frozenset[LiftedAtom]
    delete_effects: frozenset[LiftedAtom]
    controller: Controller

    def ground(self, objects: Sequence[Object]) -> GroundOperator:
        """Bind the operator's variables to objects."""
        return GroundOperator(self, tuple(objects))


@dataclass(frozen=True)
class GroundOperator:
    """An operator bound to objects: one step of a skeleton."""

    operator: Operator
    objects: tuple[Object, ...]

    def __post_init__(self) -> None:
        if len(self.objects) != len(self.operator.parameters):
            raise ValueError(f"{self.operator.name}: wrong number of objects")
        for var, obj in zip(self.operator.parameters, self.objects, strict=True):
            if not obj.type.is_subtype_of(var.type):
                raise ValueError(f"{self.operator.name}: {obj.name} is not a {var.type.name}")

    @cached_property
    def _binding(self) -> dict[Variable, Object]:
        return dict(zip(self.operator.parameters, self.objects, strict=True))

    @cached_property
    def preconditions(self) -> frozenset[GroundAtom]:
        """Grounded preconditions."""
        return frozenset(a.ground(self._binding) for a in self.operator.preconditions)

    @cached_property
    def add_effects(self) -> frozenset[GroundAtom]:
        """Grounded add effects."""
        return frozenset(a.ground(self._binding) for a in self.operator.add_effects)

    @cached_property
    def delete_effects(self) -> frozenset[GroundAtom]:
        """Grounded delete effects."""
        return frozenset(a.ground(self._binding) for a in self.operator.delete_effects)

    @property
    def controller(self) -> Controller:
        """The operator's controller."""
        return self.operator.controller

    @cached_property
    def key(self) -> str:
        """Typed operator key: controller plus object types, e.g. `Place[book,shelf]`."""
        return f"{self.controller.name}[{','.join(o.type.name for o in self.objects)}]"

    @property
    def name(self) -> str:
        """Human-readable ground name, e.g. `Pick(book0)`."""
        return f"{self.operator.name}({','.join(o.name for o in self.objects)})"

    def __str__(self) -> str:
        return self.name


Skeleton = tuple[GroundOperator, ...]


class State:
    """Continuous state: a feature vector per object, plus a cache for derived structures.

    States are treated as immutable: `with_updates` returns a new state. The cache holds
    things computed from the state (e.g. a collision world) so repeated samples from the
    same state reuse them.
    """

    __slots__ = ("data", "cache")

    def __init__(self, data: Mapping[Object, np.ndarray]) -> None:
        self.data: dict[Object, np.ndarray] = {
            obj: np.asarray(vec, dtype=float) for obj, vec in data.items()
        }
        self.cache: dict[str, Any] = {}

    def __getitem__(self, obj: Object) -> np.ndarray:
        return self.data[obj]

    def __contains__(self, obj: object) -> bool:
        return obj in self.data

    @property
    def objects(self) -> list[Object]:
        """Objects in a stable (sorted) order."""
        return sorted(self.data)

    def objects_of_type(self, type_: Type) -> list[Object]:
        """Objects whose type descends from `type_`, sorted."""
        return [o for o in self.objects if o.type.is_subtype_of(type_)]

    def get(self, obj: Object, feature: str) -> float:
        """One named feature of an object."""
        return float(self.data[obj][obj.type.feature_names.index(feature)])

    def with_updates(self, updates: Mapping[Object, np.ndarray]) -> State:
        """A new state with some objects' feature vectors replaced."""
        data = dict(self.data)
        data.update(updates)
        return State(data)

    def allclose(self, other: State, atol: float = 1e-9) -> bool:
        """Same objects and numerically equal features."""
        return set(self.data) == set(other.data) and all(
            np.allclose(self.data[o], other.data[o], atol=atol) for o in self.data
        )

    def __repr__(self) -> str:
        body = ", ".join(
            f"{o.name}={np.round(v, 3).tolist()}" for o, v in sorted(self.data.items())
        )
        return f"State({body})"


@dataclass(frozen=True)
class Task:
    """A planning problem: initial state and goal atoms."""

    init: State
    goal: frozenset[GroundAtom]
    domain: str = ""  # the generating domain (one member of a suite, for example)

    @property
    def objects(self) -> list[Object]:
        """All objects of the problem, sorted."""
        return self.init.objects


def ground_all(operators: Iterable[Operator], objects: Sequence[Object]) -> list[GroundOperator]:
    """Every type-consistent grounding of the operators over the objects (no repeated objects)."""
    result = []
    for op in operators:
        candidates = [[o for o in objects if o.type.is_subtype_of(v.type)] for v in op.parameters]
        for combo in product(*candidates):
            if len(set(combo)) == len(combo):
                result.append(op.ground(combo))
    return result

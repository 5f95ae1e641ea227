"""Skeleton generation: a backend's plan first, then alternatives, all cached per problem."""

from __future__ import annotations

import heapq
import itertools
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field

from tamp_ll.core.structs import GroundAtom, GroundOperator, Object, Operator, Skeleton, ground_all
from tamp_ll.planning.pddl import domain_pddl, problem_pddl
from tamp_ll.planning.task_planners import PlanText, TaskPlanner

# Abstract problem signature: equal signatures have equal skeletons.
ProblemKey = tuple[str, frozenset[Object], frozenset[GroundAtom], frozenset[GroundAtom]]


@dataclass
class SkeletonCache:
    """Skeletons found so far for each abstract problem."""

    store: dict[ProblemKey, list[Skeleton]] = field(default_factory=dict)
    exhausted: set[ProblemKey] = field(default_factory=set)
    hits: int = 0
    misses: int = 0


def h_add(
    atoms: frozenset[GroundAtom], goal: frozenset[GroundAtom], ops: Sequence[GroundOperator]
) -> float:
    """Additive relaxed-plan heuristic (inf when the goal is relaxed-unreachable)."""
    cost = dict.fromkeys(atoms, 0.0)
    changed = True
    while changed:
        changed = False
        for op in ops:
            if not all(p in cost for p in op.preconditions):
                continue
            op_cost = 1.0 + sum(cost[p] for p in op.preconditions)
            for a in op.add_effects:
                if cost.get(a, float("inf")) > op_cost:
                    cost[a] = op_cost
                    changed = True
    if not all(g in cost for g in goal):
        return float("inf")
    return sum(cost[g] for g in goal)


def enumerate_skeletons(
    init_atoms: frozenset[GroundAtom],
    goal: frozenset[GroundAtom],
    ground_ops: Sequence[GroundOperator],
    max_expansions: int = 20_000,
) -> Iterator[Skeleton]:
    """Goal-reaching operator sequences in greedy best-first order (h_add, then length).

    No closed list, so after the first plan the search keeps yielding different ones; paths
    that revisit one of their own abstract states are pruned.
    """
    tie = itertools.count()
    frontier: list[tuple[float, int, int, frozenset[GroundAtom], Skeleton, frozenset]] = []
    h0 = h_add(init_atoms, goal, ground_ops)
    if h0 == float("inf"):
        return
    heapq.heappush(frontier, (h0, 0, next(tie), init_atoms, (), frozenset([init_atoms])))
    expansions = 0
    while frontier and expansions < max_expansions:
        _, depth, _, atoms, path, visited = heapq.heappop(frontier)
        if goal <= atoms:
            yield path
            continue
        expansions += 1
        for op in ground_ops:
            if not op.preconditions <= atoms:
                continue
            child = (atoms - op.delete_effects) | op.add_effects
            if child in visited:
                continue
            h = h_add(child, goal, ground_ops)
            if h == float("inf"):
                continue
            heapq.heappush(
                frontier, (h, depth + 1, next(tie), child, path + (op,), visited | {child})
            )


class SkeletonGenerator:
    """Yields up to `max_skeletons` distinct skeletons for a task, reusing the cache."""

    def __init__(
        self,
        domain_name: str,
        types: Sequence,
        predicates: Sequence,
        operators: Sequence[Operator],
        objects: Sequence[Object],
        init_atoms: frozenset[GroundAtom],
        goal: frozenset[GroundAtom],
        backend: TaskPlanner,
        cache: SkeletonCache | None = None,
    ) -> None:
        self.domain_name = domain_name
        self.types = types
        self.predicates = predicates
        self.operators = operators
        self.objects = list(objects)
        self.init_atoms = init_atoms
        self.goal = goal
        self.backend = backend
        self.cache = cache if cache is not None else SkeletonCache()
        self.key: ProblemKey = (domain_name, frozenset(objects), init_atoms, goal)
        self._alternatives: Iterator[Skeleton] | None = None

    def get(self, index: int) -> Skeleton | None:
        """The index-th skeleton (0 = the backend's plan), or None if there is none."""
        found = self.cache.store.setdefault(self.key, [])
        if index < len(found):
            self.cache.hits += 1
            return found[index]
        if self.key in self.cache.exhausted:
            return None
        self.cache.misses += 1
        while len(found) <= index:
            skeleton = self._backend_plan() if not found else self._next_alternative(found)
            if skeleton is None:
                self.cache.exhausted.add(self.key)
                return None
            found.append(skeleton)
        return found[index]

    def _backend_plan(self) -> Skeleton | None:
        text = self.backend.solve(
            domain_pddl(self.domain_name, self.types, self.predicates, self.operators),
            problem_pddl(self.domain_name, self.objects, self.init_atoms, self.goal),
        )
        return None if text is None else self._to_skeleton(text)

    def _next_alternative(self, found: list[Skeleton]) -> Skeleton | None:
        if self._alternatives is None:
            ground_ops = ground_all(self.operators, self.objects)
            self._alternatives = enumerate_skeletons(self.init_atoms, self.goal, ground_ops)
        for skeleton in self._alternatives:
            if skeleton not in found:
                return skeleton
        return None

    def _to_skeleton(self, text: PlanText) -> Skeleton:
        ops = {op.name.lower(): op for op in self.operators}
        objs = {o.name.lower(): o for o in self.objects}
        return tuple(ops[name].ground([objs[a] for a in args]) for name, args in text)

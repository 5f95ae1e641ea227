"""A tiny symbolic-only domain whose sample counts can be worked out by hand."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tamp_ll.core import (
    Controller,
    Domain,
    GroundAtom,
    GroundOperator,
    LiftedAtom,
    Object,
    Operator,
    Predicate,
    Sampler,
    State,
    Task,
    Type,
    Variable,
)
from tamp_ll.planning.task_planners import PlanText

SLOT = Type("slot", ("value", "blocked"))
DONE = Predicate("Done", (SLOT,))
FILL = Controller("Fill", ("value",), (0.0,), (1.0,))
_s = Variable("s", SLOT)
FILL_OP = Operator(
    "Fill", (_s,), frozenset(), frozenset({LiftedAtom(DONE, (_s,))}), frozenset(), FILL
)


class ToyDomain(Domain):
    """Slots filled in a fixed order; a step passes iff its param is at least 0.5.

    A slot with `blocked` = 1 makes the simulator itself fail (step returns None).
    """

    name = "toy"

    def __init__(self, num_slots: int = 2, blocked: Sequence[int] = ()) -> None:
        self.slots = [Object(f"s{i}", SLOT) for i in range(num_slots)]
        self.blocked = set(blocked)

    types = property(lambda self: (SLOT,))
    predicates = property(lambda self: (DONE,))
    operators = property(lambda self: (FILL_OP,))

    def sample_task(self, rng: np.random.Generator) -> Task:
        data = {s: np.array([0.0, float(i in self.blocked)]) for i, s in enumerate(self.slots)}
        return Task(State(data), frozenset(GroundAtom(DONE, (s,)) for s in self.slots), "toy")

    def step(self, state: State, ground_op: GroundOperator, params: np.ndarray) -> State | None:
        slot = ground_op.objects[0]
        if state[slot][1] > 0.5:
            return None
        return state.with_updates({slot: np.array([float(params[0]), 0.0])})

    def abstract(self, state: State) -> frozenset[GroundAtom]:
        return frozenset(GroundAtom(DONE, (s,)) for s in state.objects if state[s][0] >= 0.5)

    def features(self, state: State, objects: Sequence[Object]) -> np.ndarray:
        return np.concatenate([state[o] for o in objects])

    def aux_signals(
        self, state: State, ground_op: GroundOperator, params: np.ndarray
    ) -> np.ndarray:
        return np.asarray(params, dtype=float)


class InOrderPlanner:
    """Task-planner stub: fill the slots in index order (one skeleton)."""

    name = "in_order"

    def __init__(self, num_slots: int) -> None:
        self.num_slots = num_slots
        self.calls = 0

    def solve(self, domain_text: str, problem_text: str) -> PlanText | None:
        self.calls += 1
        return [("fill", (f"s{i}",)) for i in range(self.num_slots)]


class ScriptedSampler(Sampler):
    """Returns a fixed sequence of values per slot; the last value repeats forever."""

    def __init__(self, scripts: dict[str, Sequence[float]]) -> None:
        self.scripts = {k: list(v) for k, v in scripts.items()}
        self.calls: dict[str, int] = dict.fromkeys(scripts, 0)

    def sample(self, state: State, ground_op: GroundOperator, rng: np.random.Generator):
        slot = ground_op.objects[0].name
        script = self.scripts[slot]
        value = script[min(self.calls[slot], len(script) - 1)]
        self.calls[slot] += 1
        return np.array([value]), f"script_{slot}"

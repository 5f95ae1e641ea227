"""The household domain: the symbolic model, controllers, features and hand-crafted
samplers of the pybullet household families, composed.

Every family subclasses `HouseholdDomain` and only supplies a problem generator; the
controllers, operators, predicates, features and the hand-crafted samplers are shared, so a
generic sampler per controller pools across families (docs/household.md). Each part lives in
its own module: symbolic.py, kinematics.py, controllers.py (with reach.py and physics.py),
features.py, handcrafted.py and tasks.py.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from tamp_ll.core.interfaces import DEFAULT_FEATURE_GROUP, Domain, PlanStep
from tamp_ll.core.structs import (
    GroundAtom,
    GroundOperator,
    Object,
    Operator,
    Predicate,
    State,
    Task,
    Type,
)
from tamp_ll.domains.household import features as feats
from tamp_ll.domains.household import geometry as geo
from tamp_ll.domains.household import handcrafted, kinematics, symbolic
from tamp_ll.domains.household.catalog import ABSTRACT_TYPES, CONCRETE_TYPES
from tamp_ll.domains.household.controllers import HouseholdControllers
from tamp_ll.domains.household.features import FeatureSpec
from tamp_ll.domains.household.kinematics import CARRY_GAP, entity_vector, hand_home
from tamp_ll.domains.household.physics import PhysicsWorld
from tamp_ll.domains.household.symbolic import (
    INSIDE,
    IS_CLOSED,
    LOCKED,
    NEXT_TO,
    ON_TOP,
    OPERATORS,
    POLISHED,
    PREDICATES,
    UNDER,
)
from tamp_ll.domains.household.tasks import sample_valid_task

# Re-exported: the families and tests import these from here (each is defined once, above).
__all__ = [
    "CARRY_GAP",
    "INSIDE",
    "IS_CLOSED",
    "LOCKED",
    "NEXT_TO",
    "ON_TOP",
    "OPERATORS",
    "POLISHED",
    "UNDER",
    "HouseholdDomain",
    "entity_vector",
    "hand_home",
]


class HouseholdDomain(Domain):
    """Shared mechanics of the pybullet household families."""

    name = "household"
    sampler_namespace = "household"

    def __init__(self, settle_steps: int, features: FeatureSpec = DEFAULT_FEATURE_GROUP) -> None:
        """`features` names the feature set (the `features` config group, features.py)."""
        # One pybullet client per domain (DIRECT), dropped when pickled (controllers.py).
        self.simulator = HouseholdControllers(settle_steps)
        self.feature_set = feats.feature_set(features)
        self.feature_group = self.feature_set.group

    # ----- lifecycle ----------------------------------------------------------------------
    @property
    def physics(self) -> PhysicsWorld:
        """This domain's pybullet world (connected on first use)."""
        return self.simulator.physics

    @property
    def settle_steps(self) -> int:
        """The settle's cap: a released object not at rest after this many steps fails."""
        return self.simulator.settle_steps

    @property
    def last_failure(self) -> str | None:
        """Why the last failed step failed (for diagnostics and tests)."""
        return self.simulator.last_failure

    def close(self) -> None:
        """Disconnect the pybullet client (a later call reconnects)."""
        self.simulator.close()

    # ----- symbolic model (symbolic.py) ---------------------------------------------------
    @property
    def types(self) -> tuple[Type, ...]:
        """Abstract and concrete types (all families share them)."""
        return ABSTRACT_TYPES + CONCRETE_TYPES

    @property
    def predicates(self) -> tuple[Predicate, ...]:
        """The household predicates."""
        return PREDICATES

    @property
    def operators(self) -> tuple[Operator, ...]:
        """NavigateTo, Grasp*, Place*, Open, Close, Lock, Clean (NavigateTo's params in the
        feature set's frame: world offsets, or the target's frame under `scene`)."""
        return self.feature_set.operators

    def abstract(self, state: State) -> frozenset[GroundAtom]:
        """Atoms of a state (cached on it)."""
        return symbolic.abstract(state)

    def reachable(self, state: State, obj: Object) -> bool:
        """Reachable(obj): its box (a lockable's handle or latch) near the shoulder."""
        return symbolic.reachable(state, obj)

    def on_top(self, state: State, obj: Object, target: Object) -> bool:
        """OnTop(obj, target): resting on one of the target's support faces."""
        return symbolic.on_top(state, obj, target)

    def inside(self, state: State, obj: Object, container: Object) -> bool:
        """Inside(obj, container): within the container's interior."""
        return symbolic.inside(state, obj, container)

    def under(self, state: State, obj: Object, target: Object) -> bool:
        """Under(obj, target): on the floor beneath the target's underside."""
        return symbolic.under(state, obj, target)

    def next_to(self, state: State, obj: Object, target: Object) -> bool:
        """NextTo(obj, target): beside the target's footprint, at overlapping heights."""
        return symbolic.next_to(state, obj, target)

    # ----- geometry of a state (kinematics.py) --------------------------------------------
    @staticmethod
    def floor_of(state: State) -> Object:
        """The room's floor object."""
        return kinematics.floor_of(state)

    @staticmethod
    def held_object(state: State) -> Object | None:
        """The carried object, if any."""
        return kinematics.held_object(state)

    # ----- simulation (controllers.py) ----------------------------------------------------
    def step(self, state: State, ground_op: GroundOperator, params: np.ndarray) -> State | None:
        """Run one controller; None when it fails (`last_failure` says why)."""
        return self.simulator.step(state, ground_op, params)

    def base_collides(self, state: State, x: float, y: float, yaw: float) -> bool:
        """The base at (x, y, yaw) penetrates a body (the hand-crafted rejection test)."""
        return self.simulator.base_collides(state, x, y, yaw)

    def proposal_rejected(
        self, state: State, ground_op: GroundOperator, params: np.ndarray
    ) -> bool:
        """A NavigateTo whose base collides at the params' pose (the hand-crafted test)."""
        if ground_op.controller.name != symbolic.NAVIGATE.name:
            return False
        return handcrafted.navigate_rejected(
            state,
            ground_op.objects[0],
            np.asarray(params, dtype=float),
            self.base_collides,
            kinematics.target_frame_nav(ground_op.controller.param_names),
        )

    def free_drift(self, state: State, seconds: float) -> float:
        """Largest displacement (m) of any object not held over `seconds` of free simulation
        from `state` (the hand parked): a state at rest drifts a fraction of a millimetre."""
        return self.simulator.free_drift(state, seconds)

    # ----- learning interface (features.py) -----------------------------------------------
    def features(self, state: State, objects: Sequence[Object]) -> np.ndarray:
        """The composed feature set's features of the operator objects (features.py)."""
        return self.feature_set.compute(state, objects)

    def feature_names(self, ground_op: GroundOperator) -> tuple[str, ...]:
        """The composed feature set's names for this operator (features.py)."""
        return self.feature_set.names(ground_op)

    def aux_signals(
        self, state: State, ground_op: GroundOperator, params: np.ndarray
    ) -> np.ndarray:
        """Intended targets: world frame and the target object's frame (no simulation)."""
        return feats.aux_signals(state, ground_op, params)

    def aux_signals_batch(
        self, state: State, ground_op: GroundOperator, params: np.ndarray
    ) -> np.ndarray:
        """`aux_signals` of every row of params at once, equal to the per-row form."""
        return feats.aux_signals_batch(state, ground_op, params)

    # ----- hand-crafted sampler (handcrafted.py) ------------------------------------------
    def handcrafted_draw(
        self,
        state: State,
        ground_op: GroundOperator,
        rng: np.random.Generator,
        max_tries: int | None = None,
    ) -> tuple[np.ndarray, int]:
        """The prior work's distributions (issue 10); returns (params, tries <= max_tries)."""
        return handcrafted.handcrafted_draw(state, ground_op, rng, self.base_collides, max_tries)

    def place_faces(self, state: State, name: str, objs: tuple[Object, ...]) -> list[geo.Face]:
        """The faces a hand-crafted Place* draws from, in the target's frame."""
        return handcrafted.place_faces(state, name, objs)

    # ----- problems (tasks.py) ------------------------------------------------------------
    def sample_task(self, rng: np.random.Generator) -> Task:
        """Retry the family's generator until it produces a valid layout."""
        return sample_valid_task(self.name, self.generate, rng)

    def generate(self, rng: np.random.Generator) -> Task | None:
        """One attempt at a problem; None if the random layout was infeasible."""
        raise NotImplementedError

    # ----- rendering (render.py) ----------------------------------------------------------
    def render(
        self, state: State, path: str | Path, plan: Sequence[PlanStep] | None = None
    ) -> None:
        """PNG of a state (or a plan: base poses along it over the final state)."""
        from tamp_ll.domains.household.render import render_household

        render_household(self, state, Path(path), plan)

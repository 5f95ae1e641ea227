"""The Domain and Sampler interfaces (docs/architecture.md, "Interfaces")."""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

from tamp_ll.core.structs import (
    Controller,
    GroundAtom,
    GroundOperator,
    Object,
    Operator,
    Predicate,
    State,
    Task,
    Type,
)

# One rendered plan step: the ground operator, the params used and the state it produced.
PlanStep = tuple[GroundOperator, np.ndarray, State]

# The `features` config group a domain computes its features with (conf/features/). The
# default, the paper's, names features plainly; another group prefixes every feature name
# with "<group>:", so a model's recorded feature names say which group it reads.
DEFAULT_FEATURE_GROUP = "operator"
FEATURE_GROUP_SEPARATOR = ":"
SCENE_FEATURE_GROUP = "scene"  # the scene-aware group every domain family may offer


# How `scene` summarizes the other objects: the k nearest the target (padded, masked), or
# an occupancy grid of the container's interior (planar only).
NEAREST_SUMMARY = "nearest"
OCCUPANCY_SUMMARY = "occupancy"


@dataclass(frozen=True)
class FeatureSpecSettings:
    """A parsed `features` config node: its group and the `scene` summary's settings."""

    group: str
    neighbors: int
    radius: float
    summary: str = NEAREST_SUMMARY
    cells: int = 0  # occupancy grid cells per side (summary=occupancy)
    nav_params: str | None = None  # household scene: NavigateTo's params, target or world frame


def parse_feature_spec(
    spec: str | Mapping[str, Any],
    default_neighbors: int,
    default_radius: float,
    default_cells: int = 0,
    summaries: Sequence[str] = (NEAREST_SUMMARY,),
    nav_frames: Sequence[str] = (),
) -> FeatureSpecSettings:
    """The settings of a `features` config; ValueError names what is wrong.

    `scene` takes `neighbors` (k) and `radius` (the family's defaults otherwise), and, where
    the family offers more than one, `summary` (one of `summaries`) and `cells`, and where it
    offers them, `nav_params` (one of `nav_frames`, the first the default); the default group
    has no settings (the defaults are returned unused).
    """
    settings = {"name": spec} if isinstance(spec, str) else dict(spec)
    group = settings.pop("name", None)
    groups = (DEFAULT_FEATURE_GROUP, SCENE_FEATURE_GROUP)
    if group not in groups:
        raise ValueError(f"unknown features group '{group}' (choose from: {', '.join(groups)})")
    known: tuple[str, ...] = ()
    if group == SCENE_FEATURE_GROUP:
        known = ("neighbors", "radius", "summary", "cells") + (
            ("nav_params",) if nav_frames else ()
        )
    unknown = sorted(set(settings) - set(known))
    if unknown:
        raise ValueError(f"features={group} has no setting {', '.join(unknown)}")
    neighbors = settings.get("neighbors", default_neighbors)
    radius = settings.get("radius", default_radius)
    summary = settings.get("summary", NEAREST_SUMMARY)
    cells = settings.get("cells", default_cells)
    if isinstance(neighbors, bool) or not isinstance(neighbors, int) or neighbors < 0:
        raise ValueError(f"features.neighbors must be an integer >= 0, got {neighbors!r}")
    if isinstance(radius, bool) or not isinstance(radius, int | float) or not radius >= 0:
        raise ValueError(f"features.radius must be a number >= 0, got {radius!r}")
    if summary not in summaries:
        raise ValueError(
            f"features.summary must be one of {', '.join(summaries)} here, got {summary!r}"
        )
    if summary == OCCUPANCY_SUMMARY:
        if isinstance(cells, bool) or not isinstance(cells, int) or cells < 1:
            raise ValueError(f"features.cells must be an integer >= 1, got {cells!r}")
        unused = sorted({"neighbors", "radius"} & set(settings))
        if unused:  # they shape only the nearest summary
            raise ValueError(f"features.{unused[0]} has no effect with features.summary=occupancy")
    elif "cells" in settings:
        raise ValueError("features.cells needs features.summary=occupancy")
    nav = settings.get("nav_params", nav_frames[0] if nav_frames else None)
    if nav_frames and nav not in nav_frames:
        raise ValueError(f"features.nav_params must be one of {', '.join(nav_frames)}, got {nav!r}")
    return FeatureSpecSettings(
        str(group), int(neighbors), float(radius), str(summary), int(cells), nav
    )


# Draws one sampler call may reject before it gives up and returns its last draw: the
# hand-crafted household NavigateTo sampler and the learned samplers' proposal pre-check
# (`Domain.proposal_rejected`); every draw is a sample charged to the budget B.
PROPOSAL_TRIES = 50


def feature_group_of(feature_names: Sequence[str]) -> str:
    """The `features` group a feature schema belongs to (its names' prefix, if any)."""
    if not feature_names or FEATURE_GROUP_SEPARATOR not in feature_names[0]:
        return DEFAULT_FEATURE_GROUP
    return feature_names[0].split(FEATURE_GROUP_SEPARATOR, 1)[0]


class Domain(ABC):
    """A TAMP domain: symbolic model, simulator, features, aux signals and rendering."""

    name: str
    # Prefix of the sampler-model keys of this domain's operators (`household/Grasp`), so that
    # controllers of unrelated domain families never share a learned model. Empty for the
    # planar pick-and-place suite, whose members share their controllers on purpose.
    sampler_namespace: str = ""
    # The domain its models are scoped to (lifelong.model_scope=domain; its name was then
    # appended to `sampler_namespace`), or None: its models are shared with its family.
    model_scope: str | None = None
    # The `features` group of `features` / `feature_names` (DEFAULT_FEATURE_GROUP unless the
    # domain composes another one).
    feature_group: str = DEFAULT_FEATURE_GROUP

    @property
    @abstractmethod
    def types(self) -> tuple[Type, ...]:
        """Object types, including abstract parents used in operator signatures."""

    @property
    @abstractmethod
    def predicates(self) -> tuple[Predicate, ...]:
        """All predicates the abstraction produces."""

    @property
    @abstractmethod
    def operators(self) -> tuple[Operator, ...]:
        """Lifted operators, each tied to a controller."""

    @cached_property
    def controllers(self) -> tuple[Controller, ...]:
        """Distinct controllers of the operators, in order of first use."""
        seen: dict[str, Controller] = {}
        for op in self.operators:
            seen.setdefault(op.controller.name, op.controller)
        return tuple(seen.values())

    @abstractmethod
    def sample_task(self, rng: np.random.Generator) -> Task:
        """Draw a fresh problem."""

    @abstractmethod
    def step(self, state: State, ground_op: GroundOperator, params: np.ndarray) -> State | None:
        """Simulate one controller execution; None when the action fails."""

    @abstractmethod
    def abstract(self, state: State) -> frozenset[GroundAtom]:
        """Atoms that hold in a continuous state."""

    @abstractmethod
    def features(self, state: State, objects: Sequence[Object]) -> np.ndarray:
        """The sampler's conditioning vector for an operator applied to `objects`."""

    def feature_names(self, ground_op: GroundOperator) -> tuple[str, ...]:
        """Names of the entries of `features` for this operator (the controller's schema).

        Learned models record it and refuse data or domains whose schema differs. The
        default names each object's features by argument position.
        """
        return tuple(
            f"arg{i}.{name}"
            for i, obj in enumerate(ground_op.objects)
            for name in obj.type.feature_names
        )

    @abstractmethod
    def aux_signals(
        self, state: State, ground_op: GroundOperator, params: np.ndarray
    ) -> np.ndarray:
        """Intended geometric effect of params, computed analytically (no simulation).

        It must depend on the state only through the operator's features (`features`):
        learned samplers cache candidates, and their scores, per feature vector.
        """

    def aux_signals_batch(
        self, state: State, ground_op: GroundOperator, params: np.ndarray
    ) -> np.ndarray:
        """`aux_signals` of each row of params (n, d) -> (n, D); domains may vectorize it."""
        return np.stack([self.aux_signals(state, ground_op, p) for p in params])

    def proposal_rejected(
        self, state: State, ground_op: GroundOperator, params: np.ndarray
    ) -> bool:
        """True when params fail the domain's cheap test before simulation (never by default).

        The household domain rejects NavigateTo base poses that collide, the test its
        hand-crafted sampler applies; learned samplers apply it to their proposals with
        `sampler.proposal_precheck` (samplers/base.py: `LearnedSampler.prechecked`).
        """
        return False

    def render(
        self, state: State, path: str | Path, plan: Sequence[PlanStep] | None = None
    ) -> None:
        """Write a PNG of the state (and of a plan, when given); optional."""
        raise NotImplementedError(f"domain {self.name} has no renderer")

    @property
    def can_render(self) -> bool:
        """True when the domain overrides `render` (experiments skip pictures otherwise)."""
        return type(self).render is not Domain.render


@dataclass(frozen=True)
class SampleOutcome:
    """What the planner learned from one counted sampler call: did its step pass?"""

    ground_op: GroundOperator  # the operator the call was made for (the same object)
    source: str  # the component that produced the params (`sample`'s source)
    passed: bool  # simulated without failure and the step's atoms held
    cost: int = 1  # samples the call spent (a sampler's internal tries included)


class Sampler(ABC):
    """Proposes continuous parameters for one skeleton step.

    The planner reports, in call order, the outcome of every call it counted (`observe`);
    for a call that passed, as soon as the search decides it, whether the next step passed
    from the state it made (`observe_next`); and, when the problem ends, which of those
    calls the returned plan is made of (`observe_plan`). Samplers that learn nothing from
    outcomes ignore all three.
    """

    @abstractmethod
    def sample(
        self, state: State, ground_op: GroundOperator, rng: np.random.Generator
    ) -> tuple[np.ndarray, str]:
        """Return (params, source), source naming the component that produced them."""

    def sample_with_cost(
        self,
        state: State,
        ground_op: GroundOperator,
        rng: np.random.Generator,
        max_cost: int | None = None,
    ) -> tuple[np.ndarray, str, int]:
        """(params, source, samples spent): what the planner calls.

        The cost is the number of params the call tested against the world (a collision or
        feasibility check, a simulated step), the returned ones included; params only
        scored by a network (aux-head scoring, NSRT's classifier) cost nothing (the rule:
        `tamp_ll.samplers.base`, docs/architecture.md "What counts as a sample"). B counts
        costs, while the per-step limit M counts calls. `max_cost` is what is left of B
        (None: unbounded); a sampler that tests tries internally stops there, and the planner
        ends the search as a failure when a call reports more.
        """
        params, source = self.sample(state, ground_op, rng)
        return params, source, 1

    def use_budgets(  # noqa: B027 - optional hook
        self, max_samples_per_step: int, max_samples_total: int | None
    ) -> None:
        """The planner's M and B (None: unbounded), told before each problem's `reset`."""

    def reset(self) -> None:  # noqa: B027 - optional hook
        """Forget per-problem caches (called before each problem)."""

    def observe(self, outcome: SampleOutcome) -> None:  # noqa: B027 - optional hook
        """The outcome of the problem's next simulated call (never of one that would cross B)."""

    def observe_next(self, position: int, next_passed: bool) -> None:  # noqa: B027
        """Call `position` (in `observe` order), which passed: its next step then passed from
        the state it made (or it completed the plan), or used up its M calls there. Reported
        at most once per call; never for a call whose successor the search left undecided."""

    def observe_plan(self, plan_calls: Sequence[int]) -> None:  # noqa: B027 - optional hook
        """The problem ended: positions (in `observe` order) of the returned plan's calls.

        Empty when the problem was not solved; called once per problem, after its last call.
        """

    def describe(self) -> dict[str, Any]:
        """Small JSON-able description for logs."""
        return {"type": type(self).__name__}


class CostedSampler(Sampler):
    """A sampler whose primary method is `sample_with_cost`; `sample` drops the cost."""

    @abstractmethod
    def sample_with_cost(
        self,
        state: State,
        ground_op: GroundOperator,
        rng: np.random.Generator,
        max_cost: int | None = None,
    ) -> tuple[np.ndarray, str, int]:
        """(params, source, samples spent, at most `max_cost`)."""

    def sample(
        self, state: State, ground_op: GroundOperator, rng: np.random.Generator
    ) -> tuple[np.ndarray, str]:
        """(params, source) of `sample_with_cost`."""
        return self.sample_with_cost(state, ground_op, rng)[:2]

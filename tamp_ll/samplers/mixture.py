"""The mixture of specialized, generic and base samplers, weighted per call."""

from __future__ import annotations

from bisect import bisect_right
from collections.abc import Sequence
from dataclasses import dataclass
from itertools import accumulate
from typing import Any

import numpy as np

from tamp_ll.core.interfaces import Domain, SampleOutcome
from tamp_ll.core.keys import controller_key, generic_key, specialized_key
from tamp_ll.core.structs import GroundOperator, State
from tamp_ll.models.bank import GENERIC, SPECIALIZED, CheckpointError, ModelBank, ModelSpec
from tamp_ll.samplers.base import PRECHECK_AUTO, LearnedSampler, Scorer
from tamp_ll.samplers.competence import entry_key, outcome_weighting
from tamp_ll.samplers.weighting import (
    MIXTURE_EPS,
    Candidate,
    GeometricWeighting,
    MixtureCall,
    Weighting,
    uniform_error,
)

# An untrained specialized model (a type never seen): fixed 0.5 generic + 0.5 base (the
# paper's rule; the competence weighting decides these calls from its evidence instead).
UNKNOWN_TYPE_GENERIC_WEIGHT = 0.5


@dataclass
class _OperatorPlan:
    """What serves one ground operator during a problem."""

    ground_op: GroundOperator
    keys: dict[str, tuple[str, str]]  # component -> (table, key)
    models: dict[str, Any]  # component -> model or None
    has_specialized: bool
    requests: list[tuple[str, str, Any]]  # (table, key, model) of the trained components
    names: list[str]  # the base component, then the trained ones, in weight order
    base: str
    norm: np.ndarray | None
    geometric: bool  # the paper's weighting: computed inline from batch-scored errors
    base_inverse: float  # 1 / (sqrt(D) + eps)
    candidates: int  # candidates each learned component proposes per call
    entries: list[str]  # competence evidence key of each of `names`


def check_base_share(value: object) -> float:
    """`sampler.base_share`: a number in [0, 1) (1 would be the base sampler alone)."""
    if isinstance(value, bool) or not isinstance(value, int | float) or not 0.0 <= value < 1.0:
        raise ValueError(f"sampler.base_share must be a number in [0, 1), got {value!r}")
    return float(value)


def choose_index(weights: list[float], rng: np.random.Generator) -> int:
    """`rng.choice(len(weights), p=weights)` without its array overhead: same draw, same result.

    NumPy's choice normalizes the cumulative sum, takes one `rng.random()` and searches
    it (side right); this does the same in plain floats.
    """
    cumulative = list(accumulate(weights))
    total = cumulative[-1]
    return bisect_right([c / total for c in cumulative], rng.random())


class MixtureSampler(LearnedSampler):
    """`sampler=mixture|cd_mixture`: one component chosen per call by `weighting`.

    Per call each trained learned component proposes one candidate; the weighting turns the
    candidates into weights (the base sampler always a component) and the chosen
    component's candidate is returned (the base draws a fresh sample); with
    `proposal_precheck`, redrawn from that component while the domain rejects it. With
    `base_share` > 0 that share of calls is the base sampler's before any weighting. With no
    specialized model for the operator's types the weights are fixed: 0.5 generic, 0.5 base. A
    weighting that learns from the planner's outcomes (competence) decides every call itself,
    and the planner's outcomes are forwarded to it (`observe`, `observe_next`, `observe_plan`).
    """

    def __init__(
        self,
        domain: Domain,
        weighting: Weighting | None = None,
        checkpoint: str | None = None,
        bank: ModelBank | None = None,
        base_sampler: str = "auto",
        candidate_batch_size: int | str | None = None,
        training_scope: str | None = None,
        reuse_unchosen: bool = False,
        proposal_precheck: bool | str = PRECHECK_AUTO,
        base_share: float = 0.0,
    ) -> None:
        self.weighting = weighting if weighting is not None else GeometricWeighting()
        # Exploration (issue 32): this share of calls goes to the base sampler before any
        # weighting, so the learner's own plans keep base-sampled data (0: the paper's).
        self.base_share = check_base_share(base_share)
        # The paper's mixture discards the components' candidates it did not choose. With
        # reuse_unchosen they wait at the head of their batch for the next call at that state:
        # about half the reverse passes, a different (measured) mixture.
        self.reuse_unchosen = bool(reuse_unchosen)
        if self.reuse_unchosen and getattr(self.weighting, "candidates_per_component", 1) > 1:
            raise ValueError("reuse_unchosen and candidates_per_component > 1 do not combine")
        pooled = (SPECIALIZED, GENERIC)
        self.specs = tuple(ModelSpec(s.pooling, aux=self.weighting.aux) for s in pooled)
        self.last_weights: dict[str, float] = {}
        # id(ground op) -> what serves it (tables, models, norm); cleared per problem.
        self._plans: dict[int, _OperatorPlan] = {}
        super().__init__(
            domain,
            checkpoint,
            bank,
            base_sampler,
            candidate_batch_size,
            training_scope,
            proposal_precheck,
        )

    def required_models(self) -> tuple[ModelSpec, ...]:
        """Specialized and generic tables (of the weighting's aux target)."""
        return self.specs

    def candidates_per_call(self) -> int:
        """Each call takes `candidates_per_component` candidates of every trained component
        (1: the paper's mixture; `best_of_5`: 5), so `candidate_batch_size=auto` is M x that."""
        return int(getattr(self.weighting, "candidates_per_component", 1))

    def check_bank(self, bank: ModelBank) -> None:
        """Aux-error weightings need the bank's aux normalization (for their aux target) of
        every controller of this domain the bank has models for; a shared bank may also hold
        controllers this domain does not use (household families)."""
        if self.weighting.needs_norm:
            suffix = self.weighting.norm_suffix
            own = {controller_key(self.domain, c) for c in self.domain.controllers}
            missing = sorted(
                k
                for k in bank.schemas
                if k in own and bank.norm_for(self.domain.name, k + suffix) is None
            )
            if missing:
                raise CheckpointError(
                    f"bank has no aux normalization for {', '.join(missing)}; it is estimated "
                    "when the bank is trained (experiment=offline) or by experiment=aux_norm"
                )

    def sample_with_cost(
        self,
        state: State,
        ground_op: GroundOperator,
        rng: np.random.Generator,
        max_cost: int | None = None,
    ) -> tuple[np.ndarray, str, int]:
        """Params, the component that produced them and the samples spent."""
        plan = self._plan(ground_op)
        base = plan.base
        # No draw from the generator at the paper's 0, nor where no model serves the
        # operator (the call is the base sampler's anyway): before its first update every
        # method plans the stream exactly as its base sampler does.
        if self.base_share and plan.requests and rng.random() < self.base_share:
            self.last_weights = {base: 1.0}
            return self.base_draw(state, ground_op, rng, max_cost)
        x = self.state_features(state, ground_op)
        competence = outcome_weighting(self)
        if competence is not None:
            return self._competence_draw(plan, competence, state, ground_op, x, rng, max_cost)
        if not plan.has_specialized:
            generic = plan.models[GENERIC.pooling]
            if generic is not None and rng.random() < UNKNOWN_TYPE_GENERIC_WEIGHT:
                self.last_weights = {GENERIC.pooling: UNKNOWN_TYPE_GENERIC_WEIGHT, base: 0.5}
                return self._checked(plan, GENERIC.pooling, state, ground_op, x, rng, max_cost)
            self.last_weights = (
                {GENERIC.pooling: 0.5, base: 0.5} if generic is not None else {base: 1.0}
            )
            return self.base_draw(state, ground_op, rng, max_cost)
        # One candidate per trained component; their batches refill in one joint pass, and
        # where the weighting can, every fresh candidate is scored there in one vectorized go.
        weighting, norm = self.weighting, plan.norm

        def scorer(params: np.ndarray, predicted: np.ndarray) -> np.ndarray | None:
            return weighting.batch_errors(self.domain, state, ground_op, params, predicted, norm)

        drawn = self.cache.draw_each(plan.requests, x, rng, scorer, not self.reuse_unchosen)
        for _ in range(plan.candidates - 1):  # best of n: the lowest-error candidate stands
            more = self.cache.draw_each(plan.requests, x, rng, scorer)
            drawn = [
                new if new[2] is not None and old[2] is not None and new[2] < old[2] else old
                for old, new in zip(drawn, more, strict=True)
            ]
        names = plan.names  # the base first, then the trained components
        if plan.geometric and all(error is not None for _, _, error in drawn):
            # The geometric rule on the batch-scored errors, without building its inputs.
            inverse = [plan.base_inverse] + [1.0 / (e + MIXTURE_EPS) for _, _, e in drawn]
            total = sum(inverse)
            shares = [v / total for v in inverse]
            self.last_weights = dict(zip(names, shares, strict=True))
        else:
            candidates = {
                name: Candidate(*triple) for name, triple in zip(names[1:], drawn, strict=True)
            }
            call = MixtureCall(self.domain, state, ground_op, x, candidates, base, norm)
            weights = weighting.weights(call)
            self.last_weights = weights
            names = list(weights)
            shares = [weights[n] for n in names]
        choice = names[choose_index(shares, rng)]
        if choice == base:
            return self.base_draw(state, ground_op, rng, max_cost)
        position = plan.names.index(choice) - 1
        if self.reuse_unchosen:
            self.cache.consume(*plan.keys[choice], x)
        return self._checked(
            plan, choice, state, ground_op, x, rng, max_cost, drawn[position][0], scorer
        )

    def _checked(
        self,
        plan: _OperatorPlan,
        choice: str,
        state: State,
        ground_op: GroundOperator,
        x: np.ndarray,
        rng: np.random.Generator,
        max_cost: int | None,
        params: np.ndarray | None = None,
        scorer: Scorer | None = None,
    ) -> tuple[np.ndarray, str, int]:
        """The chosen learned component's proposal (`params`, else its next candidate),
        pre-checked: a rejected one is redrawn from the same component (`prechecked`)."""
        kind, key = plan.keys[choice]
        request = [(kind, key, plan.models[choice])]

        def redraw() -> np.ndarray:
            # The scorer keeps refilled batches scored, as the weighting's own draws are.
            return self.cache.draw_each(request, x, rng, scorer)[0][0]

        first = redraw() if params is None else params
        checked, cost = self.prechecked(state, ground_op, first, redraw, max_cost)
        return checked, choice, cost

    def _competence_draw(
        self,
        plan: _OperatorPlan,
        competence: Any,
        state: State,
        ground_op: GroundOperator,
        x: np.ndarray,
        rng: np.random.Generator,
        max_cost: int | None,
    ) -> tuple[np.ndarray, str, int]:
        """The competence weighting's choice; only the chosen component draws a candidate,
        unless the geometric weights of every candidate are combined in."""
        names, geometric, drawn = plan.names, None, None
        scorer: Scorer | None = None
        if competence.combine_geometric and plan.requests and plan.norm is not None:
            domain, norm = self.domain, plan.norm

            def geometric_errors(params: np.ndarray, predicted: np.ndarray) -> np.ndarray:
                return competence.batch_errors(domain, state, ground_op, params, predicted, norm)

            scorer = geometric_errors
            drawn = self.cache.draw_each(plan.requests, x, rng, scorer, not self.reuse_unchosen)
            inverse = [plan.base_inverse] + [1.0 / (e + MIXTURE_EPS) for _, _, e in drawn]
            geometric = [v / sum(inverse) for v in inverse]
        shares = competence.shares(plan.entries, rng, geometric)
        self.last_weights = dict(zip(names, shares, strict=True))
        choice = names[choose_index(shares, rng)] if len(names) > 1 else plan.base
        if choice == plan.base:
            return self.base_draw(state, ground_op, rng, max_cost)
        position = names.index(choice) - 1
        if drawn is None:
            return self._checked(plan, choice, state, ground_op, x, rng, max_cost)
        if self.reuse_unchosen:
            self.cache.consume(*plan.keys[choice], x)
        return self._checked(
            plan, choice, state, ground_op, x, rng, max_cost, drawn[position][0], scorer
        )

    def observe(self, outcome: SampleOutcome) -> None:
        """Pass a counted call's outcome to an outcome-learning weighting (competence)."""
        competence = outcome_weighting(self)
        if competence is None:
            return
        plan = self._plans[id(outcome.ground_op)]
        entry = plan.entries[plan.names.index(outcome.source)]
        competence.observe(entry, outcome.passed, outcome.cost)

    def observe_next(self, position: int, next_passed: bool) -> None:
        """Pass a call's next-step outcome to an outcome-learning weighting."""
        competence = outcome_weighting(self)
        if competence is not None:
            competence.observe_next(position, next_passed)

    def observe_plan(self, plan_calls: Sequence[int]) -> None:
        """Credit the returned plan's calls to an outcome-learning weighting."""
        competence = outcome_weighting(self)
        if competence is not None:
            competence.observe_plan(plan_calls)

    def _plan(self, ground_op: GroundOperator) -> _OperatorPlan:
        """The tables, models and norm that serve an operator, kept for the problem."""
        known = self._plans.get(id(ground_op))
        if known is not None and known.ground_op is ground_op:
            return known
        bank = self.require_bank()
        spec_table, gen_table = self.specs
        controller = generic_key(self.domain, ground_op)
        keys = {
            SPECIALIZED.pooling: (spec_table.kind, specialized_key(self.domain, ground_op)),
            GENERIC.pooling: (gen_table.kind, controller),
        }
        models = {name: bank.get(kind, key) for name, (kind, key) in keys.items()}
        trained = [name for name, model in models.items() if model is not None]
        norm = bank.norm_for(self.domain.name, controller + self.weighting.norm_suffix)
        base = self.base.source if hasattr(self.base, "source") else "base"
        geometric = norm is not None and (
            type(self.weighting) is GeometricWeighting
            or bool(getattr(self.weighting, "combine_geometric", False))
        )
        typed = keys[SPECIALIZED.pooling][1]
        names = [base, *trained]
        entries = [entry_key(self.domain.name, typed, base, "")] + [
            entry_key(self.domain.name, typed, name, ":".join(keys[name])) for name in trained
        ]
        plan = _OperatorPlan(
            ground_op=ground_op,
            keys=keys,
            models=models,
            has_specialized=models[SPECIALIZED.pooling] is not None,
            requests=[(*keys[name], models[name]) for name in trained],
            names=names,
            base=base,
            norm=norm,
            geometric=geometric,
            base_inverse=(1.0 / (uniform_error(len(norm)) + MIXTURE_EPS) if geometric else 0.0),
            candidates=int(getattr(self.weighting, "candidates_per_component", 1)),
            entries=entries,
        )
        self._plans[id(ground_op)] = plan
        return plan

    def reset(self) -> None:
        """Drop cached candidates and operator keys (those of the previous problem)."""
        super().reset()
        self._plans.clear()
        competence = outcome_weighting(self)
        if competence is not None:
            competence.reset()

    def describe(self) -> dict[str, object]:
        """Method, models, base sampler and weighting, for logs."""
        described = {**super().describe(), "weighting": self.weighting.describe()}
        if self.base_share:
            described["base_share"] = self.base_share
        return described

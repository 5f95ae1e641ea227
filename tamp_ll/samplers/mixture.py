"""The mixture of specialized, generic and base samplers, weighted per call."""

from __future__ import annotations

from bisect import bisect_right
from itertools import accumulate

import numpy as np

from tamp_ll.core.interfaces import Domain
from tamp_ll.core.keys import generic_key, specialized_key
from tamp_ll.core.structs import GroundOperator, State
from tamp_ll.models.bank import GENERIC, SPECIALIZED, CheckpointError, ModelBank, ModelSpec
from tamp_ll.samplers.base import LearnedSampler
from tamp_ll.samplers.weighting import Candidate, GeometricWeighting, MixtureCall, Weighting

# An untrained specialized model (a type never seen): fixed 0.5 generic + 0.5 base.
UNKNOWN_TYPE_GENERIC_WEIGHT = 0.5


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
    component's candidate is returned (the base draws a fresh sample). With no specialized
    model for the operator's types the weights are fixed: 0.5 generic, 0.5 base.
    """

    def __init__(
        self,
        domain: Domain,
        weighting: Weighting | None = None,
        checkpoint: str | None = None,
        bank: ModelBank | None = None,
        base_sampler: str = "auto",
        candidate_batch_size: int | None = None,
        training_scope: str | None = None,
    ) -> None:
        self.weighting = weighting if weighting is not None else GeometricWeighting()
        pooled = (SPECIALIZED, GENERIC)
        self.specs = tuple(ModelSpec(s.pooling, aux=self.weighting.aux) for s in pooled)
        self.last_weights: dict[str, float] = {}
        # id(ground op) -> (the op, its table keys, its controller key); cleared per problem.
        self._keys: dict[int, tuple[GroundOperator, dict[str, tuple[str, str]], str]] = {}
        super().__init__(
            domain, checkpoint, bank, base_sampler, candidate_batch_size, training_scope
        )

    def required_models(self) -> tuple[ModelSpec, ...]:
        """Specialized and generic tables (of the weighting's aux target)."""
        return self.specs

    def check_bank(self, bank: ModelBank) -> None:
        """Aux-error weightings need the bank's aux normalization (for their aux target)."""
        if self.weighting.needs_norm:
            suffix = self.weighting.norm_suffix
            missing = sorted(
                k for k in bank.schemas if bank.norm_for(self.domain.name, k + suffix) is None
            )
            if missing:
                raise CheckpointError(
                    f"bank has no aux normalization for {', '.join(missing)}; it is estimated "
                    "when the bank is trained (experiment=offline) or by experiment=aux_norm"
                )

    def sample_with_cost(
        self, state: State, ground_op: GroundOperator, rng: np.random.Generator
    ) -> tuple[np.ndarray, str, int]:
        """Params, the component that produced them and the samples spent."""
        bank = self.require_bank()
        keys, controller = self._table_keys(ground_op)
        models = {name: bank.get(kind, key) for name, (kind, key) in keys.items()}
        x = self.state_features(state, ground_op)
        base = self.base.source if hasattr(self.base, "source") else "base"
        if models[SPECIALIZED.pooling] is None:
            generic = models[GENERIC.pooling]
            if generic is not None and rng.random() < UNKNOWN_TYPE_GENERIC_WEIGHT:
                self.last_weights = {GENERIC.pooling: UNKNOWN_TYPE_GENERIC_WEIGHT, base: 0.5}
                kind, key = keys[GENERIC.pooling]
                return self.cache.draw(kind, key, generic, x, rng)[0], GENERIC.pooling, 1
            self.last_weights = (
                {GENERIC.pooling: 0.5, base: 0.5} if generic is not None else {base: 1.0}
            )
            return self.base_draw(state, ground_op, rng)
        # One candidate per trained component; their batches refill in one joint pass, and
        # where the weighting can, every fresh candidate is scored there in one vectorized go.
        trained = [name for name, model in models.items() if model is not None]
        requests = [(*keys[name], models[name]) for name in trained]
        norm = bank.norm_for(self.domain.name, controller + self.weighting.norm_suffix)

        def scorer(params: np.ndarray, predicted: np.ndarray) -> np.ndarray | None:
            return self.weighting.batch_errors(
                self.domain, state, ground_op, params, predicted, norm
            )

        drawn = self.cache.draw_each(requests, x, rng, scorer)
        candidates = {name: Candidate(*triple) for name, triple in zip(trained, drawn, strict=True)}
        call = MixtureCall(self.domain, state, ground_op, x, candidates, base, norm)
        self.last_weights = weights = self.weighting.weights(call)
        names = list(weights)
        choice = names[choose_index([weights[n] for n in names], rng)]
        if choice == base:
            return self.base_draw(state, ground_op, rng)
        return candidates[choice].params, choice, 1

    def _table_keys(self, ground_op: GroundOperator) -> tuple[dict[str, tuple[str, str]], str]:
        """(component -> (table, key)) and the controller key of an operator, kept per problem."""
        known = self._keys.get(id(ground_op))
        if known is not None and known[0] is ground_op:
            return known[1], known[2]
        spec_table, gen_table = self.specs
        controller = generic_key(self.domain, ground_op)
        keys = {
            SPECIALIZED.pooling: (spec_table.kind, specialized_key(self.domain, ground_op)),
            GENERIC.pooling: (gen_table.kind, controller),
        }
        self._keys[id(ground_op)] = (ground_op, keys, controller)
        return keys, controller

    def reset(self) -> None:
        """Drop cached candidates and operator keys (those of the previous problem)."""
        super().reset()
        self._keys.clear()

    def describe(self) -> dict[str, object]:
        """Method, models, base sampler and weighting, for logs."""
        return {**super().describe(), "weighting": self.weighting.describe()}

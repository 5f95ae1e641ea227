"""Single-model sampler methods: specialized or generic diffusion, and the NSRT baseline.

Each falls back on the base sampler (uniform in 2D) until its model exists, then draws only
from it, as in the paper's non-mixture baselines; with `proposal_precheck` a proposal the
domain rejects is redrawn from the same model (`LearnedSampler.prechecked`).
"""

from __future__ import annotations

import numpy as np

from tamp_ll.core.interfaces import Domain
from tamp_ll.core.keys import generic_key, specialized_key
from tamp_ll.core.structs import GroundOperator, State
from tamp_ll.models.bank import NSRT, POOLINGS, ModelBank, ModelSpec
from tamp_ll.samplers.base import PRECHECK_AUTO, LearnedSampler

NSRT_SOURCE = "nsrt"


class DiffusionSampler(LearnedSampler):
    """`sampler=specialized|generic|cd_generic`: one diffusion model per key."""

    def __init__(
        self,
        domain: Domain,
        pooling: str = "specialized",
        checkpoint: str | None = None,
        bank: ModelBank | None = None,
        base_sampler: str = "auto",
        candidate_batch_size: int | str | None = None,
        training_scope: str | None = None,
        proposal_precheck: bool | str = PRECHECK_AUTO,
    ) -> None:
        if pooling not in POOLINGS:
            raise ValueError(f"unknown pooling '{pooling}' (choose from: {', '.join(POOLINGS)})")
        self.spec = ModelSpec(pooling)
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
        """One table: specialized or generic."""
        return (self.spec,)

    def model_key(self, ground_op: GroundOperator) -> str:
        """The bank key serving an operator."""
        if self.spec.pooling == "specialized":
            return specialized_key(self.domain, ground_op)
        return generic_key(self.domain, ground_op)

    def sample_with_cost(
        self,
        state: State,
        ground_op: GroundOperator,
        rng: np.random.Generator,
        max_cost: int | None = None,
    ) -> tuple[np.ndarray, str, int]:
        """A cached candidate of the operator's model (pre-checked), or a base draw while it
        has none."""
        bank = self.require_bank()
        kind, key = self.spec.kind, self.model_key(ground_op)
        model = bank.get(kind, key)
        if model is None:
            return self.base_draw(state, ground_op, rng, max_cost)
        x = self.domain.features(state, ground_op.objects)

        def redraw() -> np.ndarray:
            return self.cache.draw(kind, key, model, x, rng)[0]

        params, cost = self.prechecked(state, ground_op, redraw(), redraw, max_cost)
        return params, self.spec.pooling, cost


class NSRTSampler(LearnedSampler):
    """`sampler=nsrt`: Gaussian regressor proposals filtered by a classifier (Chitnis 2022)."""

    def required_models(self) -> tuple[ModelSpec, ...]:
        """The NSRT table (one model per typed operator)."""
        return (NSRT,)

    def sample_with_cost(
        self,
        state: State,
        ground_op: GroundOperator,
        rng: np.random.Generator,
        max_cost: int | None = None,
    ) -> tuple[np.ndarray, str, int]:
        """An accepted proposal of the operator's model (pre-checked), or a base draw while
        it has none. The classifier's rejections are network scores, not samples (the cost
        rule, samplers/base.py): the cost is 1, or the pre-check's draws."""
        bank = self.require_bank()
        model = bank.get(NSRT.kind, specialized_key(self.domain, ground_op))
        if model is None:
            return self.base_draw(state, ground_op, rng, max_cost)
        x = self.domain.features(state, ground_op.objects)

        def redraw() -> np.ndarray:
            return model.sample(x, rng)[0]

        params, cost = self.prechecked(state, ground_op, redraw(), redraw, max_cost)
        return params, NSRT_SOURCE, cost

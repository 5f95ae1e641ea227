"""The hand-crafted base sampler of domains that ship one (the household scenes)."""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from tamp_ll.core.interfaces import CostedSampler, Domain
from tamp_ll.core.structs import GroundOperator, State

HANDCRAFTED = "handcrafted"


@runtime_checkable
class HandcraftedDomain(Protocol):
    """A domain that proposes parameters itself, as prior work's hand-written samplers do."""

    def handcrafted_draw(
        self,
        state: State,
        ground_op: GroundOperator,
        rng: np.random.Generator,
        max_tries: int | None = None,
    ) -> tuple[np.ndarray, int]:
        """(params, internal tries <= `max_tries`): the params it tested against the world
        (a collision check), rejected ones and the returned one included; each is a sample
        (samplers/base.py, "What counts as a sample")."""
        ...


class HandcraftedSampler(CostedSampler):
    """Delegates to the domain's hand-crafted distributions; reports their internal tries."""

    source = HANDCRAFTED

    def __init__(self, domain: Domain) -> None:
        if not isinstance(domain, HandcraftedDomain):
            raise ValueError(f"domain {domain.name} has no hand-crafted sampler")
        self.domain = domain

    def sample_with_cost(
        self,
        state: State,
        ground_op: GroundOperator,
        rng: np.random.Generator,
        max_cost: int | None = None,
    ) -> tuple[np.ndarray, str, int]:
        """The domain's proposal and how many tries it took (at most `max_cost`)."""
        params, tries = self.domain.handcrafted_draw(state, ground_op, rng, max_cost)
        return np.asarray(params, dtype=float), self.source, int(tries)

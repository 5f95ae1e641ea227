"""What every learned sampler method shares: its bank, its base sampler, its candidate cache.

A sampler *method* is one module plus one `conf/sampler/<name>.yaml` whose `_target_` is its
class. It declares the bank tables it needs (`required_models`) and which data they see in
the offline study (`training_scope`: the evaluated domain's, or every domain's); experiments
train the union of what their methods need and hand each method the bank with `attach`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch

from tamp_ll.core.interfaces import Domain, Sampler
from tamp_ll.core.structs import GroundOperator, State
from tamp_ll.models.bank import CheckpointError, ModelBank, ModelSpec
from tamp_ll.models.diffusion import DiffusionModel
from tamp_ll.samplers.handcrafted import HandcraftedDomain, HandcraftedSampler
from tamp_ll.samplers.uniform import UniformSampler

BASE_SAMPLERS = ("auto", "uniform", "handcrafted")
TRAINING_SCOPES = ("domain", "all")


def make_base_sampler(domain: Domain, name: str = "auto") -> Sampler:
    """The sampler a learned method falls back on: uniform, or the domain's hand-crafted one.

    `auto` picks the hand-crafted sampler where the domain has one (household), else uniform.
    """
    if name not in BASE_SAMPLERS:
        raise ValueError(f"unknown base sampler '{name}' (choose from: {', '.join(BASE_SAMPLERS)})")
    if name == "handcrafted" or (name == "auto" and isinstance(domain, HandcraftedDomain)):
        return HandcraftedSampler(domain)
    return UniformSampler()


def required_models(sampler: Sampler) -> tuple[ModelSpec, ...]:
    """The bank tables a sampler draws from (none for uniform or hand-crafted samplers)."""
    return sampler.required_models() if isinstance(sampler, LearnedSampler) else ()


class CandidateCache:
    """Batches of (params, predicted aux) from one reverse pass, handed out one at a time.

    The reverse process costs about the same for 1 or 25 samples on a CPU, so a component
    draws `batch_size` candidates per (table, key, x) and serves later calls at that state
    from them. Cleared before every problem.
    """

    def __init__(self, batch_size: int) -> None:
        if batch_size <= 0:
            raise ValueError(f"candidate batch size must be positive, got {batch_size}")
        self.batch_size = batch_size
        self._batches: dict[tuple[str, str, bytes], list[Any]] = {}
        self.reverse_passes = 0

    def clear(self) -> None:
        """Forget every batch."""
        self._batches.clear()

    def __len__(self) -> int:
        return len(self._batches)

    def draw(
        self, kind: str, key: str, model: DiffusionModel, x: np.ndarray, rng: np.random.Generator
    ) -> tuple[np.ndarray, np.ndarray]:
        """The next (params, predicted aux) of this (table, key, state)."""
        cache_key = (kind, key, x.tobytes())
        entry = self._batches.get(cache_key)
        if entry is None or entry[2] >= len(entry[0]):
            generator = torch.Generator().manual_seed(int(rng.integers(2**62)))
            xs = np.repeat(x[None, :], self.batch_size, axis=0)
            params = model.sample(xs, generator)
            entry = self._batches[cache_key] = [params, model.predict_aux(x, params), 0]
            self.reverse_passes += 1
        index = entry[2]
        entry[2] += 1
        return entry[0][index], entry[1][index]


class LearnedSampler(Sampler):
    """Base of the methods that draw from a bank: checkpoint loading, fallback, cache."""

    training_scope = "domain"

    def __init__(
        self,
        domain: Domain,
        checkpoint: str | None = None,
        bank: ModelBank | None = None,
        base_sampler: str = "auto",
        candidate_batch_size: int | None = None,
        training_scope: str | None = None,
    ) -> None:
        self.domain = domain
        self.base = make_base_sampler(domain, base_sampler)
        if training_scope is not None:
            if training_scope not in TRAINING_SCOPES:
                raise ValueError(
                    f"unknown training_scope '{training_scope}' "
                    f"(choose from: {', '.join(TRAINING_SCOPES)})"
                )
            self.training_scope = training_scope
        if candidate_batch_size is not None and candidate_batch_size <= 0:
            raise ValueError(
                f"sampler.candidate_batch_size must be positive or null, got {candidate_batch_size}"
            )
        self._candidate_batch_size = candidate_batch_size
        self.bank: ModelBank | None = None
        self.cache = CandidateCache(candidate_batch_size or 1)
        if bank is None and checkpoint:
            bank = ModelBank.load(checkpoint)
        if bank is not None:
            self.attach(bank)

    def required_models(self) -> tuple[ModelSpec, ...]:
        """The bank tables this method draws from."""
        raise NotImplementedError

    def attach(self, bank: ModelBank) -> None:
        """Draw from `bank` from now on (it may keep changing, as in the lifelong stream)."""
        bank.check_compatible(self.domain)
        self.check_bank(bank)
        self.bank = bank
        self.cache = CandidateCache(self._candidate_batch_size or bank.config.candidate_batch_size)

    def check_bank(self, bank: ModelBank) -> None:
        """Method-specific requirements on a compatible bank (none by default)."""

    def require_bank(self) -> ModelBank:
        """The attached bank (a clear error if there is none)."""
        if self.bank is None:
            raise CheckpointError(
                f"sampler {type(self).__name__} needs a trained bank: "
                "sampler.checkpoint=<run dir of experiment=offline>/bank.pt"
            )
        return self.bank

    def reset(self) -> None:
        """Drop cached candidates (states of the previous problem)."""
        self.cache.clear()

    def base_draw(
        self, state: State, ground_op: GroundOperator, rng: np.random.Generator
    ) -> tuple[np.ndarray, str, int]:
        """A draw of the base sampler (its internal tries counted)."""
        return self.base.sample_with_cost(state, ground_op, rng)

    def sample(
        self, state: State, ground_op: GroundOperator, rng: np.random.Generator
    ) -> tuple[np.ndarray, str]:
        """Params and the component that produced them."""
        return self.sample_with_cost(state, ground_op, rng)[:2]

    def describe(self) -> dict[str, Any]:
        """Method, models and base sampler, for logs."""
        models = sorted(f"{k}:{key}" for k, key, _ in self.bank.models()) if self.bank else []
        return {
            "type": type(self).__name__,
            "base": type(self.base).__name__,
            "models": models,
        }

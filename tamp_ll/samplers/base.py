"""What every learned sampler method shares: its bank, its base sampler, its candidate cache.

A sampler *method* is one module plus one `conf/sampler/<name>.yaml` whose `_target_` is its
class. It declares the bank tables it needs (`required_models`) and which data they see in
the offline study (`training_scope`: the evaluated domain's, or every domain's); experiments
train the union of what their methods need and hand each method the bank with `attach`.

What counts as a sample (the one cost rule of every `Sampler.sample_with_cost`; the same
text is in docs/architecture.md). Params simulated or tested against the world are a
sample: a simulated step (`Domain.step`), a domain's collision or feasibility check before
simulation (the hand-crafted NavigateTo's tries, `Domain.proposal_rejected` under
`proposal_precheck`). Params only scored, by a network or by arithmetic, are not: the
mixture's aux-head scoring of candidates (the analytic aux signals z they are compared with
are intended effects, nothing is simulated or checked), so neither the unchosen component's
candidate nor `best_of_5`'s four unused candidates per component cost anything; NSRT's
classifier and its rejections, and the check of params against the controller's box. A
call's cost is the number of distinct params it tested, the returned ones included and
counted once (their test and their simulation are one sample): 1 for a call that tests
nothing before the planner simulates its params. B and `num_samples_drawn` count costs, M counts
calls. A call that reports more than is left of B (`max_cost`; the shipped samplers stop
their tries there) ends the search unsimulated: its tries are drawn (`num_samples_drawn`,
`source_counts`, `PlanResult.overrun`), the failure is charged B (`num_samples`).
"""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from tamp_ll.core.interfaces import (
    DEFAULT_FEATURE_GROUP,
    PROPOSAL_TRIES,
    CostedSampler,
    Domain,
    Sampler,
)
from tamp_ll.core.structs import GroundOperator, State
from tamp_ll.models.bank import CheckpointError, ModelBank, ModelSpec
from tamp_ll.samplers.handcrafted import HandcraftedDomain, HandcraftedSampler
from tamp_ll.samplers.uniform import UniformSampler

BASE_SAMPLERS = ("auto", "uniform", "handcrafted")
TRAINING_SCOPES = ("domain", "all")
FEATURE_CACHE = "sampler_features"  # State.cache entry: (id(domain), objects) -> features
PRECHECK_AUTO = "auto"  # sampler.proposal_precheck: on under features=scene, off under operator
# sampler.candidate_batch_size: auto sizes each batch to the planner's per-step budget M (the
# calls one step makes at a state before it backtracks) times the candidates a call takes.
CANDIDATE_BATCH_AUTO = "auto"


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


def precheck_enabled(value: Any, domain: Domain) -> bool:
    """`sampler.proposal_precheck`: true, false, or auto (on for a `features` group other than
    the paper's `operator`, that is `scene`)."""
    if isinstance(value, bool):
        return value
    if isinstance(value, str) and value.lower() in ("true", "false"):  # a quoted bool
        return value.lower() == "true"
    if value == PRECHECK_AUTO:
        return domain.feature_group.split("[", 1)[0] != DEFAULT_FEATURE_GROUP
    raise ValueError(f"sampler.proposal_precheck must be auto, true or false, got {value!r}")


def candidate_batch_setting(value: Any) -> int | str | None:
    """`sampler.candidate_batch_size`: null (the bank's `model.candidate_batch_size`, 25 by
    default), auto (M, the planner's `max_samples_per_step`) or a positive integer."""
    if value is None or value == CANDIDATE_BATCH_AUTO:
        return value
    if isinstance(value, int) and not isinstance(value, bool) and value > 0:
        return value
    raise ValueError(
        "sampler.candidate_batch_size must be a positive integer, auto (M, the planner's "
        f"max_samples_per_step) or null (the bank's model.candidate_batch_size), got {value!r}"
    )


CandidateRequest = tuple[str, str, Any]  # (table, key, model)
Scorer = Callable[[np.ndarray, np.ndarray], np.ndarray]  # (params, predicted aux) -> errors


class CandidateCache:
    """Batches of (params, predicted aux) from one reverse pass, handed out one at a time.

    A reverse pass costs far less per candidate for 25 samples than for 1, so a component
    draws `batch_size` candidates per (table, key, x) and serves later calls at that state
    from them. Batches of several components that run out at the same call (the mixture's
    specialized and generic models) are refilled in one stacked pass (models/sampling.py).
    Cleared before every problem.
    """

    def __init__(self, batch_size: int) -> None:
        if batch_size <= 0:
            raise ValueError(f"candidate batch size must be positive, got {batch_size}")
        self.batch_size = batch_size
        self._batches: dict[tuple[str, str, bytes], list[Any]] = {}
        self.reverse_passes = 0  # one per model and refilled batch
        self.joint_passes = 0  # stacked passes that refilled several models' batches
        self.candidates_drawn = 0
        self.candidates_used = 0
        self.refill_s = 0.0  # wall time spent in reverse passes

    def clear(self) -> None:
        """Forget every batch (the counters keep running)."""
        self._batches.clear()

    def __len__(self) -> int:
        return len(self._batches)

    def draw(
        self, kind: str, key: str, model: Any, x: np.ndarray, rng: np.random.Generator
    ) -> tuple[np.ndarray, np.ndarray]:
        """The next (params, predicted aux) of this (table, key, state)."""
        return self.draw_each([(kind, key, model)], x, rng)[0][:2]

    def draw_each(
        self,
        requests: Sequence[CandidateRequest],
        x: np.ndarray,
        rng: np.random.Generator,
        scorer: Scorer | None = None,
        consume: bool = True,
    ) -> list[tuple[np.ndarray, np.ndarray, float | None]]:
        """The next (params, predicted aux, error) of each (table, key, model) at state x.

        Each batch that ran out takes one seed from `rng`, in request order, exactly as
        separate `draw` calls would; the refills then run as one joint pass. `scorer`, when
        given, computes every fresh candidate's aux error at once (vectorized), so a call
        only looks its candidate's error up; without it the error is None. With
        `consume=False` the candidates stay at the head of their batches until `consume`.
        """
        import torch  # imported on first use: uniform runs never pay for it

        state_key = x.tobytes()
        entries: list[list[Any]] = []
        refills: list[tuple[int, Any, Any]] = []
        for position, (kind, key, model) in enumerate(requests):
            cache_key = (kind, key, state_key)
            entry = self._batches.get(cache_key)
            if entry is None or entry[2] >= len(entry[0]):
                generator = torch.Generator().manual_seed(int(rng.integers(2**62)))
                entry = self._batches[cache_key] = [None, None, 0, None]
                refills.append((position, model, generator))
            entries.append(entry)
        if refills:
            start = time.perf_counter()
            batches = self._refill([m for _, m, _ in refills], x, [g for _, _, g in refills])
            self.refill_s += time.perf_counter() - start
            for (position, _, _), (params, aux) in zip(refills, batches, strict=True):
                entries[position][0], entries[position][1] = params, aux
                if scorer is not None:
                    entries[position][3] = scorer(params, aux)
        drawn = []
        for entry in entries:
            index = entry[2]
            if consume:
                entry[2] += 1
            error = None if entry[3] is None else float(entry[3][index])
            drawn.append((entry[0][index], entry[1][index], error))
        if consume:
            self.candidates_used += len(drawn)
        return drawn

    def consume(self, kind: str, key: str, x: np.ndarray) -> None:
        """Move past the head candidate of a batch that `draw_each(consume=False)` showed."""
        self._batches[(kind, key, x.tobytes())][2] += 1
        self.candidates_used += 1

    def _refill(
        self, models: list[Any], x: np.ndarray, generators: list[Any]
    ) -> list[tuple[np.ndarray, np.ndarray]]:
        """Fresh batches for models at x: one joint NumPy pass where the models allow."""
        from tamp_ll.models.diffusion import DiffusionModel
        from tamp_ll.models.sampling import draw_candidates_jointly, stackable

        self.reverse_passes += len(models)
        self.candidates_drawn += len(models) * self.batch_size
        joint = (
            len(models) > 1
            and all(isinstance(m, DiffusionModel) for m in models)
            and all(m.config.sampling_backend == "numpy" for m in models)
            and stackable(models)
        )
        if joint:
            self.joint_passes += 1
            return draw_candidates_jointly(models, x, self.batch_size, generators)
        pairs = zip(models, generators, strict=True)
        return [m.draw_candidates(x, self.batch_size, g) for m, g in pairs]


class LearnedSampler(CostedSampler):
    """Base of the methods that draw from a bank: checkpoint loading, fallback, cache and the
    proposal pre-check (`prechecked`)."""

    training_scope = "domain"

    def __init__(
        self,
        domain: Domain,
        checkpoint: str | None = None,
        bank: ModelBank | None = None,
        base_sampler: str = "auto",
        candidate_batch_size: int | str | None = None,
        training_scope: str | None = None,
        proposal_precheck: bool | str = PRECHECK_AUTO,
    ) -> None:
        self.domain = domain
        self.base = make_base_sampler(domain, base_sampler)
        self.proposal_precheck = precheck_enabled(proposal_precheck, domain)
        # Per controller: learned draws the pre-check saw, and those it rejected (whole run).
        self.precheck_draws: Counter[str] = Counter()
        self.precheck_rejections: Counter[str] = Counter()
        if training_scope is not None:
            if training_scope not in TRAINING_SCOPES:
                raise ValueError(
                    f"unknown training_scope '{training_scope}' "
                    f"(choose from: {', '.join(TRAINING_SCOPES)})"
                )
            self.training_scope = training_scope
        self._candidate_batch_size = candidate_batch_setting(candidate_batch_size)
        self._per_step: int | None = None  # M, once a planner has said it (use_budgets)
        self.bank: ModelBank | None = None
        explicit = self._candidate_batch_size
        self.cache = CandidateCache(explicit if isinstance(explicit, int) else 1)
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
        self.cache = CandidateCache(self.refill_size())

    def candidates_per_call(self) -> int:
        """Candidates one call takes from each of its models' batches (1; the mixture's
        `best_of_n` weightings take n)."""
        return 1

    def refill_size(self) -> int:
        """Candidates per refill: the explicit setting, M x `candidates_per_call` under auto
        once a planner has given M (the bank's size before), else the bank's."""
        setting = self._candidate_batch_size
        if isinstance(setting, int):
            return setting
        if setting == CANDIDATE_BATCH_AUTO and self._per_step is not None:
            return self._per_step * self.candidates_per_call()
        return self.bank.config.candidate_batch_size if self.bank is not None else 1

    def use_budgets(self, max_samples_per_step: int, max_samples_total: int | None) -> None:
        """The planner's M and B, before each problem: `auto` sizes the batches to M."""
        if self._candidate_batch_size == CANDIDATE_BATCH_AUTO:
            self._per_step = max_samples_per_step
            self.cache.batch_size = self.refill_size()

    def use_sampling_settings(self, model_config: Mapping[str, Any]) -> dict[str, Any]:
        """Sample with a run's `model` sampling fields (k, eta, backend, batch size).

        For a bank loaded from a checkpoint: the run's settings replace the stored ones
        (`tamp_ll.models.sampling.apply_sampling_settings`); returns those applied.
        """
        from tamp_ll.models.sampling import apply_sampling_settings

        bank = self.require_bank()
        settings = apply_sampling_settings(bank, model_config)
        self.attach(bank)
        return settings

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

    def state_features(self, state: State, ground_op: GroundOperator) -> np.ndarray:
        """The domain's features of (state, operator objects), kept in the state's cache.

        The planner samples one state up to M times; states are immutable, so the features
        are computed once per state and operator objects.
        """
        cached = state.cache.setdefault(FEATURE_CACHE, {})
        key = (id(self.domain), ground_op.objects)
        x = cached.get(key)
        if x is None:
            x = cached[key] = self.domain.features(state, ground_op.objects)
            x.setflags(write=False)  # shared by every later call at this state
        return x

    def base_draw(
        self,
        state: State,
        ground_op: GroundOperator,
        rng: np.random.Generator,
        max_cost: int | None = None,
    ) -> tuple[np.ndarray, str, int]:
        """A draw of the base sampler (its internal tries counted, at most `max_cost`)."""
        return self.base.sample_with_cost(state, ground_op, rng, max_cost)

    def prechecked(
        self,
        state: State,
        ground_op: GroundOperator,
        params: np.ndarray,
        redraw: Callable[[], np.ndarray],
        max_cost: int | None = None,
    ) -> tuple[np.ndarray, int]:
        """(params, draws): a learned proposal redrawn while the domain rejects it.

        With `proposal_precheck` on, each draw is tested (clipped, as the planner will
        simulate it) with `Domain.proposal_rejected`; a rejected one is replaced by
        `redraw()`, up to PROPOSAL_TRIES draws and `max_cost`. Every draw is tested, so
        every draw is a sample (the cost rule above), as the hand-crafted sampler's tries
        are; the last draw is returned when none passes. Rejected draws leave no trace
        beyond the cost: the planner sees one call. Off, nothing is tested: cost 1.
        """
        if not self.proposal_precheck:
            return params, 1
        limit = PROPOSAL_TRIES if max_cost is None else max(1, min(PROPOSAL_TRIES, max_cost))
        name = ground_op.controller.name
        for tries in range(1, limit + 1):
            self.precheck_draws[name] += 1
            clipped = ground_op.controller.clip(params)
            if not self.domain.proposal_rejected(state, ground_op, clipped):
                return params, tries
            self.precheck_rejections[name] += 1
            if tries < limit:
                params = redraw()
        return params, limit

    def describe(self) -> dict[str, Any]:
        """Method, models, base sampler and the pre-check (with this process's counts), for
        logs and `experiment=solve`'s summary."""
        models = sorted(f"{k}:{key}" for k, key, _ in self.bank.models()) if self.bank else []
        described: dict[str, Any] = {
            "type": type(self).__name__,
            "base": type(self.base).__name__,
            "models": models,
            "proposal_precheck": self.proposal_precheck,
        }
        if self.proposal_precheck:
            described["precheck_draws"] = dict(sorted(self.precheck_draws.items()))
            described["precheck_rejections"] = dict(sorted(self.precheck_rejections.items()))
        return described

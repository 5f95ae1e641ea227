"""`sampler/weighting=competence`: each component weighed by how often its proposals work.

The planner reports the outcome of every counted call (`Sampler.observe`) and, when the
problem ends, which calls the returned plan is made of (`Sampler.observe_plan`); as soon as
the search knows it, whether a passing call's successor state let the next step pass
(`Sampler.observe_next`). The weighting keeps Beta-Bernoulli evidence per (domain, typed
operator, component) over three outcomes: "the proposal passed its step", "it ended in the
returned plan" and "its next step passed from the state it made". Per call it
draws a rate per component from its posterior (Thompson) or takes an upper confidence
bound (UCB); the best component gets the mass left after every component's floor share.

Where the evidence lives (docs/architecture.md, "Samplers and the mixture"): within a
problem the posterior updates after every call. Across problems, an `EvidenceLedger` in the
main process merges each problem's evidence in index order; a problem is planned with the
posterior as of the start of its chunk (`merge_every` problems, aligned to the index; the
lifelong stream's cycles also end a chunk) plus its own updates, so the worker count never
changes a result. In one process without a ledger (`experiment=solve`), evidence carries
over after every problem.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from tamp_ll.samplers.weighting import GeometricWeighting, MixtureCall, Weighting

OUTCOMES = ("pass", "plan", "mix", "next")
RULES = ("thompson", "ucb")
AT_UPDATE = ("reset", "decay", "keep")
PLAN_COST_AT = ("call", "end")
PASS_OK, PASS_FAIL, PLAN_OK, PLAN_FAIL, NEXT_OK, NEXT_FAIL = range(6)  # one evidence row
ROW_LENGTH = 6

# entry key -> [passed, failed, in plan, not in plan, next step passed, next step failed]
Evidence = dict[str, list[float]]


def entry_key(domain: str, typed_key: str, component: str, model: str) -> str:
    """`domain|typed key|component|model`; model is `kind:key` (empty for the base)."""
    return f"{domain}|{typed_key}|{component}|{model}"


def merge_evidence(into: Evidence, evidence: Evidence) -> None:
    """Add one problem's (or chunk's) counts into `into`, in place."""
    for key, row in evidence.items():
        target = into.setdefault(key, [0.0] * ROW_LENGTH)
        for i, value in enumerate(row):
            target[i] += value


def copy_evidence(evidence: Evidence) -> Evidence:
    """A deep copy (rows are lists); rows saved before the next-step outcome are padded."""
    return {key: [*row, *[0.0] * (ROW_LENGTH - len(row))] for key, row in evidence.items()}


class CompetenceWeighting(Weighting):
    """Components chosen by their measured success rate; the base keeps a floor share.

    `outcome`: which evidence the rate reads (`pass`: the step passed; `plan`: the call
    ended in the returned plan, credited when the problem ends; `mix`: half of pass and
    plan; `next`: the call passed and the next step then passed from the state it made, or
    it completed the plan; a passing call whose next step used up its M calls failed, and
    a call the search ended before deciding counts for neither side).
    `rule`: `thompson` (a rate drawn from each Beta posterior with the planner's generator)
    or `ucb` (posterior mean + `ucb_scale` standard deviations). Every component gets at
    least `floor`; the base gets `base_floor` until some component's posterior mean beats
    the base's on that typed operator. The rest goes to the best rate, or, with
    `combine_geometric`, is split in proportion to rate x the paper's geometric weight of
    the call's candidate. `at_update`: what a model update does to the evidence of the
    models it changed (`reset`, `decay` by `decay`, `keep`). With `count_cost` a call of c
    samples counts c trials (its internal tries are failures): rates per sample, like B.
    `plan_cost_at`: when those internal tries count against the plan outcome: at the call
    (`call`), or with the plan credit when the problem ends (`end`). With `call` a costly
    component (the hand-crafted base) loses plan rate during a problem while the others'
    plan evidence waits for the problem's end, which biases the first problems of a new
    operator against it; `end` lets every plan outcome arrive at once.
    """

    aux = "geometric"  # the same tables as the paper's mixture (one bank serves both)
    learns_from_outcomes = True

    def __init__(
        self,
        outcome: str = "pass",
        rule: str = "thompson",
        floor: float = 0.05,
        base_floor: float = 0.2,
        prior: Sequence[float] = (1.0, 1.0),
        ucb_scale: float = 1.0,
        combine_geometric: bool = False,
        at_update: str = "keep",
        decay: float = 0.5,
        merge_every: int = 10,
        count_cost: bool = True,
        plan_cost_at: str = "call",
    ) -> None:
        for name, value, options in (
            ("outcome", outcome, OUTCOMES),
            ("rule", rule, RULES),
            ("at_update", at_update, AT_UPDATE),
            ("plan_cost_at", plan_cost_at, PLAN_COST_AT),
        ):
            if value not in options:
                choices = ", ".join(options)
                raise ValueError(
                    f"unknown sampler.weighting.{name} '{value}' (choose from: {choices})"
                )
        if not 0.0 <= floor or not 0.0 <= base_floor or base_floor + 2 * floor >= 1.0:
            raise ValueError(
                "sampler.weighting.floor and base_floor must be >= 0 with base_floor + 2 floor "
                f"< 1, got floor={floor}, base_floor={base_floor}"
            )
        prior = tuple(float(p) for p in prior)
        if len(prior) != 2 or min(prior) <= 0:
            raise ValueError(f"sampler.weighting.prior must be two positive numbers, got {prior}")
        if not 0.0 <= decay <= 1.0:
            raise ValueError(f"sampler.weighting.decay must be in [0, 1], got {decay}")
        if not isinstance(merge_every, int) or isinstance(merge_every, bool) or merge_every < 1:
            raise ValueError(
                f"sampler.weighting.merge_every must be a positive integer, got {merge_every!r}"
            )
        for name, flag in (("combine_geometric", combine_geometric), ("count_cost", count_cost)):
            if not isinstance(flag, bool):
                raise ValueError(f"sampler.weighting.{name} must be true or false, got {flag!r}")
        self.count_cost = count_cost
        self.plan_cost_at = plan_cost_at
        self.outcome, self.rule = outcome, rule
        self.floor, self.base_floor = float(floor), float(base_floor)
        self.prior = prior
        self.ucb_scale = float(ucb_scale)
        self.combine_geometric = combine_geometric
        self.needs_norm = combine_geometric  # the geometric weights need the aux norm
        self.geometric = GeometricWeighting() if combine_geometric else None
        self.at_update, self.decay, self.merge_every = at_update, float(decay), merge_every
        self.posterior: Evidence = {}  # evidence before this problem
        self.problem: Evidence = {}  # this problem's evidence so far
        self.calls: list[str] = []  # entry key of each observed call, in order
        self.tries: list[float] = []  # each observed call's internal tries (cost - 1)
        self.carry_over = True  # merge each problem into `posterior` at reset (no ledger)

    # ----- evidence ---------------------------------------------------------------------
    def observe(self, entry: str, passed: bool, cost: int = 1) -> None:
        """One counted call's outcome (its plan credit comes with `observe_plan`).

        With `count_cost`, a call that spent c samples counts as c trials: its internal
        tries (a hand-crafted sampler's rejections) are failures on both outcomes, on the
        plan outcome at the call or at the problem's end (`plan_cost_at`).
        """
        row = self.problem.setdefault(entry, [0.0] * ROW_LENGTH)
        row[PASS_OK if passed else PASS_FAIL] += 1.0
        tries = float(cost - 1) if self.count_cost and cost > 1 else 0.0
        row[PASS_FAIL] += tries
        if not passed:
            row[NEXT_FAIL] += 1.0 + tries  # a failed call made no state: decided at once
        if self.plan_cost_at == "call":
            row[PLAN_FAIL] += tries
        self.calls.append(entry)
        self.tries.append(tries)

    def observe_next(self, position: int, next_passed: bool) -> None:
        """Call `position` (in `observe` order) passed; its next step passed from the state
        it made (or it completed the plan), or used up its calls there. Its internal tries
        count against it now, on the next-step outcome."""
        row = self.problem[self.calls[position]]
        row[NEXT_OK if next_passed else NEXT_FAIL] += 1.0
        row[NEXT_FAIL] += self.tries[position]

    def observe_plan(self, plan_calls: Iterable[int]) -> None:
        """Credit every observed call of the problem: in the returned plan or not."""
        in_plan = set(plan_calls)
        for position, entry in enumerate(self.calls):
            row = self.problem[entry]
            row[PLAN_OK if position in in_plan else PLAN_FAIL] += 1.0
            if self.plan_cost_at == "end":
                row[PLAN_FAIL] += self.tries[position]

    def reset(self) -> None:
        """A new problem: carry the last one's evidence over (without a ledger) and clear it."""
        if self.carry_over:
            merge_evidence(self.posterior, self.problem)
        self.problem, self.calls, self.tries = {}, [], []

    def problem_evidence(self) -> Evidence:
        """The evidence of the problem just planned (what a ledger merges)."""
        return copy_evidence(self.problem)

    def state(self) -> dict[str, Any]:
        """The posterior before the current problem (JSON-able)."""
        return {"posterior": copy_evidence(self.posterior), "carry_over": self.carry_over}

    def load_state(self, state: dict[str, Any]) -> None:
        """Plan from this posterior (a ledger's states say: carry nothing over)."""
        self.posterior = copy_evidence(state.get("posterior", {}))
        self.carry_over = bool(state.get("carry_over", True))
        self.problem, self.calls, self.tries = {}, [], []

    def beta(self, entry: str) -> tuple[float, float]:
        """(alpha, beta) of an entry's posterior on the configured outcome."""
        a0, b0 = self.prior
        row = self.posterior.get(entry)
        extra = self.problem.get(entry)
        if row is None and extra is None:
            return a0, b0
        counts = [0.0] * ROW_LENGTH
        for source in (row, extra):
            if source is not None:
                for i, value in enumerate(source):
                    counts[i] += value
        if self.outcome == "pass":
            return a0 + counts[PASS_OK], b0 + counts[PASS_FAIL]
        if self.outcome == "plan":
            return a0 + counts[PLAN_OK], b0 + counts[PLAN_FAIL]
        if self.outcome == "next":
            return a0 + counts[NEXT_OK], b0 + counts[NEXT_FAIL]
        return (
            a0 + 0.5 * (counts[PASS_OK] + counts[PLAN_OK]),
            b0 + 0.5 * (counts[PASS_FAIL] + counts[PLAN_FAIL]),
        )

    # ----- weights ----------------------------------------------------------------------
    def shares(
        self,
        entries: Sequence[str],
        rng: np.random.Generator,
        geometric: Sequence[float] | None = None,
    ) -> list[float]:
        """Weights of the components (the base first), given their entry keys."""
        if len(entries) == 1:
            return [1.0]
        params = [self.beta(entry) for entry in entries]
        means = [a / (a + b) for a, b in params]
        if self.rule == "thompson":
            rates = [float(rng.beta(a, b)) for a, b in params]
        else:
            rates = [
                m + self.ucb_scale * math.sqrt(a * b / ((a + b) ** 2 * (a + b + 1)))
                for m, (a, b) in zip(means, params, strict=True)
            ]
        beaten = any(m > means[0] for m in means[1:])
        floors = [self.floor if beaten else self.base_floor] + [self.floor] * (len(entries) - 1)
        if geometric is not None:
            scores = [r * g for r, g in zip(rates, geometric, strict=True)]
            total = sum(scores)
            split = [s / total for s in scores] if total > 0 else [1.0 / len(scores)] * len(scores)
        else:
            best = max(range(len(rates)), key=rates.__getitem__)  # ties: the earliest (base)
            split = [1.0 if i == best else 0.0 for i in range(len(rates))]
        left = 1.0 - sum(floors)
        return [f + left * s for f, s in zip(floors, split, strict=True)]

    def weights(self, call: MixtureCall) -> dict[str, float]:
        """Not used: the mixture asks `shares` with the evidence keys and its generator."""
        raise NotImplementedError("the competence weighting is driven by MixtureSampler")

    def batch_errors(self, domain, state, ground_op, params, predicted, norm):
        """The geometric errors of a batch, when combined with the geometric weights."""
        if self.geometric is None:
            return None
        return self.geometric.batch_errors(domain, state, ground_op, params, predicted, norm)

    def new_ledger(self, state: dict[str, Any] | None = None) -> EvidenceLedger:
        """A ledger with this weighting's merge and update settings (restored from `state`)."""
        return EvidenceLedger(self.merge_every, self.at_update, self.decay, state)

    def describe(self) -> str:
        """Name and settings, for logs."""
        extra = "+geometric" if self.combine_geometric else ""
        return (
            f"CompetenceWeighting({self.outcome},{self.rule}{extra},at_update={self.at_update},"
            f"plan_cost_at={self.plan_cost_at})"
        )


class EvidenceLedger:
    """The run's evidence in the main process, merged problem by problem in index order.

    `merged`: every problem merged so far; `chunk_start`: the posterior the problems of the
    current chunk are planned with. A chunk ends after a problem whose index + 1 is a
    multiple of `merge_every`, and at every model update (`at_update`).
    """

    def __init__(
        self,
        merge_every: int,
        at_update: str = "keep",
        decay: float = 0.5,
        state: dict[str, Any] | None = None,
    ) -> None:
        self.merge_every, self.at_update_rule, self.decay = merge_every, at_update, decay
        state = state or {}
        self.merged: Evidence = copy_evidence(state.get("merged", {}))
        self.chunk_start: Evidence = copy_evidence(state.get("chunk_start", {}))

    def chunks(self, indices: Sequence[int]) -> list[list[int]]:
        """Consecutive runs of indices that share a chunk (index // merge_every)."""
        out: list[list[int]] = []
        for index in indices:
            if out and out[-1][-1] // self.merge_every == index // self.merge_every:
                out[-1].append(index)
            else:
                out.append([index])
        return out

    def planning_state(self) -> dict[str, Any]:
        """What a weighting plans the current chunk's problems with (nothing carried over)."""
        return {"posterior": copy_evidence(self.chunk_start), "carry_over": False}

    def frozen_state(self) -> dict[str, Any]:
        """Every problem planned from all the evidence so far, none merged (held-out sets)."""
        return {"posterior": copy_evidence(self.merged), "carry_over": False}

    def add(self, index: int, evidence: Evidence) -> None:
        """Merge problem `index`'s evidence (called in index order)."""
        merge_evidence(self.merged, evidence)
        if (index + 1) % self.merge_every == 0:
            self.chunk_start = copy_evidence(self.merged)

    def at_update(self, updated_models: Iterable[str]) -> None:
        """A model update changed these models (`kind:key`): reset, decay or keep their
        evidence; the base's is never touched. A new chunk starts."""
        changed = set(updated_models)
        if self.at_update_rule != "keep" and changed:
            factor = 0.0 if self.at_update_rule == "reset" else self.decay
            for key, row in self.merged.items():
                if key.rpartition("|")[2] in changed:
                    self.merged[key] = [value * factor for value in row]
        self.chunk_start = copy_evidence(self.merged)

    def state(self) -> dict[str, Any]:
        """JSON-able (saved in the lifelong workspace)."""
        return {
            "merged": copy_evidence(self.merged),
            "chunk_start": copy_evidence(self.chunk_start),
        }

    def summary(self) -> dict[str, list[float]]:
        """The merged evidence rows, sorted by key (for summaries and diagnose)."""
        return {key: self.merged[key] for key in sorted(self.merged)}


def outcome_weighting(sampler: Any) -> CompetenceWeighting | None:
    """The sampler's outcome-learning weighting, if it has one (a competence mixture)."""
    weighting = getattr(sampler, "weighting", None)
    return weighting if getattr(weighting, "learns_from_outcomes", False) else None

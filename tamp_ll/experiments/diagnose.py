"""`experiment=diagnose`: does the mixture's aux error pick the component whose proposal works?

Plans fresh problems with a trained bank's mixture (`diagnose.bank_checkpoint`) exactly as
an evaluation does, and at every sampler call also draws `diagnose.candidates` extra
proposals from each component (specialized, generic, and the base sampler) with a separate
generator, simulates each one (valid = the step succeeds with its add effects) and records
each learned candidate's aux error and the mixture's weights. `diagnostics.md` reports, per
controller: how the weights are spread, how often each component's proposals are valid,
how well a lower aux error predicts validity (AUC), how often the lower-error component is
the valid one when exactly one of the two is, and how valid the candidate with the lowest
error among several of a component is. Next to the mixture's weights it reports those a
shadow competence weighting (default settings, fed the planner's outcomes, its own
generator) would give at the same calls.

Usefulness next to validity:
- the *dead-end state rate*, from planning's own calls: of the states where a controller was
  attempted and the search finished with them, the share where none of its M
  (`planner.max_samples_per_step`) calls passed;
- *next step feasible*, per component: after each of its valid probed proposals of a
  controller in `diagnose.next_step_controllers` (NavigateTo), `diagnose.next_step_probe_draws`
  draws of the base sampler (uniform in 2D, hand-crafted in household) try the skeleton's
  next step; the share of those proposals where one draw passed. That probe runs after the
  problem is planned, with its own generator, and its samples are counted apart, so planning's
  counts are the same with and without it.
"""

from __future__ import annotations

import logging
import math
import time
from collections import defaultdict
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from omegaconf import DictConfig

from tamp_ll.config.loading import ConfigError
from tamp_ll.core.interfaces import CostedSampler, Domain, SampleOutcome, Sampler
from tamp_ll.core.io import outputs_line, write_json_atomic
from tamp_ll.core.keys import generic_key, specialized_key
from tamp_ll.core.seeding import problem_rngs, seed_everything
from tamp_ll.core.structs import GroundOperator, Skeleton, State, Task
from tamp_ll.experiments.common import (
    RunContext,
    build_domain,
    build_planner_config,
    build_sampler,
    check_task_generation,
    container,
    positive_int,
)
from tamp_ll.experiments.offline import EVAL_STREAM  # the offline evaluation's problems
from tamp_ll.models.bank import CheckpointError, ModelBank
from tamp_ll.models.sampling import apply_sampling_settings
from tamp_ll.planning.sesame import PlanResult, SampleAttempt, SeSamEPlanner
from tamp_ll.samplers.competence import CompetenceWeighting
from tamp_ll.samplers.mixture import MixtureSampler
from tamp_ll.samplers.weighting import aux_error, uniform_error

log = logging.getLogger(__name__)
LEARNED = ("specialized", "generic")


def validate(cfg: DictConfig) -> None:
    """A mixture sampler, a bank checkpoint that fits the domain, positive sizes, and
    next-step controllers the domain has."""
    diag = cfg.diagnose
    positive_int(cfg, "diagnose.num_problems")
    positive_int(cfg, "diagnose.candidates")
    positive_int(cfg, "diagnose.max_calls")
    positive_int(cfg, "diagnose.next_step_probe_draws", minimum=0)
    if not diag.bank_checkpoint:
        raise ConfigError("experiment=diagnose needs diagnose.bank_checkpoint=<bank.pt>")
    domain = build_domain(cfg)
    check_task_generation(domain)
    check_next_step_controllers(cfg, domain)
    sampler = _mixture(cfg, domain)
    del sampler


def check_next_step_controllers(cfg: DictConfig, domain: Domain) -> None:
    """Every `diagnose.next_step_controllers` name is a controller of the domain.

    A misspelt name would follow no proposal: the next-step columns would stay empty and the
    run would end with exit 0 as if the probe had found nothing.
    """
    if not int(cfg.diagnose.next_step_probe_draws):
        return  # the probe is off: the names are not read
    known = [controller.name for controller in domain.controllers]
    unknown = [str(n) for n in cfg.diagnose.next_step_controllers if str(n) not in known]
    if unknown:
        raise ConfigError(
            f"diagnose.next_step_controllers: unknown controller '{unknown[0]}' in domain "
            f"{domain.name} (its controllers: {', '.join(known)})"
        )


def _mixture(cfg: DictConfig, domain: Domain) -> MixtureSampler:
    try:
        bank = ModelBank.load(str(cfg.diagnose.bank_checkpoint))
        apply_sampling_settings(bank, container(cfg.model))
        sampler = build_sampler(cfg.sampler, domain, bank=bank)
    except CheckpointError as exc:
        raise ConfigError(f"bad diagnose.bank_checkpoint: {exc}") from exc
    except ValueError as exc:
        raise ConfigError(f"bad model sampling settings: {exc}") from exc
    if not isinstance(sampler, MixtureSampler):
        raise ConfigError("experiment=diagnose studies a mixture: use sampler=mixture")
    return sampler


@dataclass
class ControllerStats:
    """What the probes saw at one controller's calls."""

    calls: int = 0
    weights: dict[str, list[float]] = field(default_factory=lambda: defaultdict(list))
    competence: dict[str, list[float]] = field(default_factory=lambda: defaultdict(list))
    valid: dict[str, list[bool]] = field(default_factory=lambda: defaultdict(list))
    errors: dict[str, list[float]] = field(default_factory=lambda: defaultdict(list))
    first_valid: dict[str, list[bool]] = field(default_factory=lambda: defaultdict(list))
    best_of_n_valid: dict[str, list[bool]] = field(default_factory=lambda: defaultdict(list))
    disagreements: int = 0  # calls where exactly one learned component's first proposal works
    lower_error_right: int = 0  # ... and the component with the lower error is that one
    # Per component, one entry per valid proposal whose next step was probed: did it pass?
    next_step_feasible: dict[str, list[bool]] = field(default_factory=lambda: defaultdict(list))


@dataclass
class DeadEndCounts:
    """Planning's states at one controller: finished ones, dead ends, and their calls."""

    states: int = 0  # states the search finished with: one call passed, or M calls failed
    dead_ends: int = 0  # ... where all M calls failed
    unfinished: int = 0  # states left before M calls with none passed (the budget ran out)
    calls: int = 0  # planning's calls at this controller
    dead_end_calls: int = 0  # ... made at its dead-end states

    def add(self, other: DeadEndCounts) -> None:
        """Add another problem's counts."""
        for name in ("states", "dead_ends", "unfinished", "calls", "dead_end_calls"):
            setattr(self, name, getattr(self, name) + getattr(other, name))


def count_dead_ends(
    attempts: Sequence[SampleAttempt], per_step: int, key_of: Callable[[GroundOperator], str]
) -> dict[str, DeadEndCounts]:
    """Group one problem's calls into states per controller (`key_of(ground_op)`)."""
    counts: dict[str, DeadEndCounts] = defaultdict(DeadEndCounts)
    # A state is the object the planner samples from at a step; the planner resets a step's
    # count after M calls, so the (M + 1)-th call at the same state (the first step under a
    # finite budget) starts a new one.
    open_states: dict[tuple[int, int, int], list[bool]] = {}
    keys: dict[tuple[int, int, int], str] = {}
    for attempt in attempts:
        where = (attempt.skeleton_index, attempt.step, id(attempt.state))
        keys[where] = key_of(attempt.ground_op)
        outcomes = open_states.setdefault(where, [])
        outcomes.append(attempt.valid)
        if len(outcomes) == per_step:
            _close_state(counts[keys[where]], outcomes, finished=True)
            del open_states[where]
    for where, outcomes in open_states.items():
        _close_state(counts[keys[where]], outcomes, finished=any(outcomes))
    return dict(counts)


def _close_state(counts: DeadEndCounts, outcomes: list[bool], finished: bool) -> None:
    counts.calls += len(outcomes)
    if not finished:
        counts.unfinished += 1
        return
    counts.states += 1
    if not any(outcomes):
        counts.dead_ends += 1
        counts.dead_end_calls += len(outcomes)


@dataclass(frozen=True)
class ValidProposal:
    """A component's valid probed proposal, kept to probe the skeleton's next step after it."""

    call: int  # index of the sampler call in its problem (= its planning attempt)
    key: str  # controller key
    component: str
    after: State


@dataclass(frozen=True)
class NextStepProbe:
    """Base-sampler draws that try the step after a valid proposal (apart from planning)."""

    draws: int
    rng: np.random.Generator

    def feasible(
        self,
        domain: Domain,
        base: Sampler,
        task: Task,
        state: State,
        op: GroundOperator,
        last: bool,
    ) -> tuple[bool, int]:
        """Whether one of the draws passes `op` at `state` (the goal too if last); samples."""
        spent = 0
        for _ in range(self.draws):
            raw, _, cost = base.sample_with_cost(state, op, self.rng)
            spent += cost
            after = domain.step(state, op, op.controller.clip(raw))
            atoms = domain.abstract(after) if after is not None else None
            if atoms is not None and op.add_effects <= atoms and (not last or task.goal <= atoms):
                return True, spent
        return False, spent

    def follow(
        self,
        planner: SeSamEPlanner,
        base: Sampler,
        task: Task,
        result: PlanResult,
        proposals: Sequence[ValidProposal],
        stats: dict[str, ControllerStats],
    ) -> int:
        """Probe the next step after each proposal of a planned problem; samples drawn."""
        skeletons: dict[int, Skeleton | None] = {}
        spent = 0
        for proposal in proposals:
            if proposal.call >= len(result.attempts):
                continue  # the call that would have crossed B: never simulated by planning
            attempt = result.attempts[proposal.call]
            index = attempt.skeleton_index
            if index not in skeletons:
                skeletons[index] = planner.skeletons(task).get(index)
            skeleton = skeletons[index]
            assert skeleton is not None  # planning refined it
            if attempt.step + 1 >= len(skeleton):
                continue  # the last step has no next one
            last = attempt.step + 2 == len(skeleton)
            next_op = skeleton[attempt.step + 1]
            ok, cost = self.feasible(planner.domain, base, task, proposal.after, next_op, last)
            spent += cost
            stats[proposal.key].next_step_feasible[proposal.component].append(ok)
        return spent


class ProbingSampler(CostedSampler):
    """Passes every call to the mixture; first probes each component with its own generator."""

    def __init__(
        self,
        mixture: MixtureSampler,
        candidates: int,
        max_calls: int,
        seed: int,
        follow: frozenset[str] = frozenset(),
    ) -> None:
        self.mixture, self.candidates, self.max_calls = mixture, candidates, max_calls
        self.rng = np.random.default_rng([seed, 31])
        self.stats: dict[str, ControllerStats] = defaultdict(ControllerStats)
        self.probed = 0
        self.follow = follow  # controller names whose valid proposals are kept
        self.calls = 0  # sampler calls of the current problem
        self.valid_proposals: list[ValidProposal] = []  # of the current problem
        # What the competence weighting would weigh at the same calls (evidence carried over).
        self.shadow = CompetenceWeighting()
        self.shadow_rng = np.random.default_rng([seed, 37])

    def use_budgets(self, max_samples_per_step: int, max_samples_total: int | None) -> None:
        """Forward the planner's budgets to the mixture (its candidate batch size)."""
        self.mixture.use_budgets(max_samples_per_step, max_samples_total)

    def reset(self) -> None:
        """Reset the mixture (its candidate cache), the shadow's problem and the call count."""
        self.mixture.reset()
        self.shadow.reset()
        self.calls = 0
        self.valid_proposals = []

    def observe(self, outcome: SampleOutcome) -> None:
        """Forward the outcome to the mixture and to the shadow competence weighting."""
        self.mixture.observe(outcome)
        plan = self.mixture._plans[id(outcome.ground_op)]
        entry = plan.entries[plan.names.index(outcome.source)]
        self.shadow.observe(entry, outcome.passed, outcome.cost)

    def observe_next(self, position: int, next_passed: bool) -> None:
        """Forward a call's next-step outcome to the mixture and the shadow."""
        self.mixture.observe_next(position, next_passed)
        self.shadow.observe_next(position, next_passed)

    def observe_plan(self, plan_calls: Sequence[int]) -> None:
        """Forward the plan credit to the mixture and the shadow."""
        self.mixture.observe_plan(plan_calls)
        self.shadow.observe_plan(plan_calls)

    def sample_with_cost(
        self,
        state: State,
        ground_op: GroundOperator,
        rng: np.random.Generator,
        max_cost: int | None = None,
    ) -> tuple[np.ndarray, str, int]:
        """Probe (while under the probe budget), then the mixture's own draw."""
        if self.probed < self.max_calls:
            self._probe(state, ground_op)
        self.calls += 1
        result = self.mixture.sample_with_cost(state, ground_op, rng, max_cost)
        if self.probed <= self.max_calls and self.mixture.last_weights:
            stats = self.stats[generic_key(self.mixture.domain, ground_op)]
            for name, weight in self.mixture.last_weights.items():
                stats.weights[name].append(weight)
            plan = self.mixture._plan(ground_op)
            shares = self.shadow.shares(plan.entries, self.shadow_rng)
            for name, share in zip(plan.names, shares, strict=True):
                stats.competence[name].append(share)
        return result

    def _valid(self, state: State, op: GroundOperator, params: np.ndarray) -> State | None:
        """The state after the step if it succeeds with its add effects, else None."""
        domain = self.mixture.domain
        after = domain.step(state, op, op.controller.clip(params))
        return after if after is not None and op.add_effects <= domain.abstract(after) else None

    def _record(
        self, key: str, op: GroundOperator, component: str, afters: list[State | None]
    ) -> list[bool]:
        """Validity of a component's proposals; keep the valid ones' states to follow."""
        if op.controller.name in self.follow:
            self.valid_proposals += [
                ValidProposal(self.calls, key, component, after)
                for after in afters
                if after is not None
            ]
        return [after is not None for after in afters]

    def _probe(self, state: State, op: GroundOperator) -> None:
        import torch

        mixture, domain = self.mixture, self.mixture.domain
        bank = mixture.require_bank()
        key = generic_key(domain, op)
        models = {
            "specialized": bank.get(mixture.specs[0].kind, specialized_key(domain, op)),
            "generic": bank.get(mixture.specs[1].kind, key),
        }
        if models["specialized"] is None or models["generic"] is None:
            return  # the unknown-type rule applies: nothing to weigh
        self.probed += 1
        stats = self.stats[key]
        stats.calls += 1
        x = domain.features(state, op.objects)
        norm = bank.norm_for(domain.name, key)
        first: dict[str, tuple[bool, float]] = {}
        for name, model in models.items():
            generator = torch.Generator().manual_seed(int(self.rng.integers(2**62)))
            params = model.sample(np.repeat(x[None], self.candidates, axis=0), generator)
            predicted = model.predict_aux(x, params)
            errors, afters = [], []
            for p, f in zip(params, predicted, strict=True):
                errors.append(aux_error(f, domain.aux_signals(state, op, p), norm))
                afters.append(self._valid(state, op, p))
            valid = self._record(key, op, name, afters)
            stats.errors[name] += errors
            stats.valid[name] += valid
            stats.first_valid[name].append(valid[0])
            stats.best_of_n_valid[name].append(valid[int(np.argmin(errors))])
            first[name] = (valid[0], errors[0])
        low, high = op.controller.low_array, op.controller.high_array
        base = [self._valid(state, op, self.rng.uniform(low, high)) for _ in range(self.candidates)]
        stats.valid["base"] += self._record(key, op, "base", base)
        (spec_ok, spec_err), (gen_ok, gen_err) = first["specialized"], first["generic"]
        if spec_ok != gen_ok:
            stats.disagreements += 1
            lower = "specialized" if spec_err < gen_err else "generic"
            stats.lower_error_right += int((lower == "specialized") == spec_ok)


def auc(scores_valid: list[float], scores_invalid: list[float]) -> float | None:
    """P(score of a valid proposal > score of an invalid one), ties half (Mann-Whitney)."""
    if not scores_valid or not scores_invalid:
        return None
    a, b = np.asarray(scores_valid)[:, None], np.asarray(scores_invalid)[None, :]
    return float(np.mean((a > b) + 0.5 * (a == b)))


def report(
    stats: dict[str, ControllerStats],
    aux_dims: dict[str, int],
    dead_ends: dict[str, DeadEndCounts] | None = None,
) -> dict[str, Any]:
    """Per probed controller: weights, validity, AUC of -error, the lower-error choice, best
    of n, next-step feasibility and planning's dead-end states."""
    out = {}
    dead_ends = dead_ends or {}
    for key, s in sorted(stats.items()):
        entry: dict[str, Any] = {"calls": s.calls, "base_error": uniform_error(aux_dims[key])}
        entry["weight_quartiles"] = {
            name: np.percentile(w, [25, 50, 75]).round(3).tolist() for name, w in s.weights.items()
        }
        entry["mean_weight"] = {name: float(np.mean(w)) for name, w in s.weights.items()}
        entry["mean_competence_weight"] = {
            name: float(np.mean(w)) for name, w in s.competence.items()
        }
        entry["valid_rate"] = {name: float(np.mean(v)) for name, v in s.valid.items() if v}
        entry["error_auc"] = {}
        entry["median_error"] = {}
        for name in LEARNED:
            errors, valid = np.asarray(s.errors[name]), np.asarray(s.valid[name], dtype=bool)
            if len(errors):
                entry["error_auc"][name] = auc(
                    (-errors[valid]).tolist(), (-errors[~valid]).tolist()
                )
                entry["median_error"][name] = float(np.median(errors))
        entry["best_of_n_valid_rate"] = {
            name: float(np.mean(v)) for name, v in s.best_of_n_valid.items() if v
        }
        entry["first_valid_rate"] = {
            name: float(np.mean(v)) for name, v in s.first_valid.items() if v
        }
        entry["disagreements"] = s.disagreements
        entry["lower_error_right"] = (
            s.lower_error_right / s.disagreements if s.disagreements else None
        )
        entry["next_step_feasible_rate"] = {
            name: float(np.mean(v)) for name, v in s.next_step_feasible.items() if v
        }
        entry["next_step_probed"] = {name: len(v) for name, v in s.next_step_feasible.items()}
        counts = dead_ends.get(key, DeadEndCounts())
        entry["dead_end"] = {
            "states": counts.states,
            "dead_ends": counts.dead_ends,
            "unfinished": counts.unfinished,
            "calls": counts.calls,
            "dead_end_calls": counts.dead_end_calls,
            "rate": counts.dead_ends / counts.states if counts.states else None,
        }
        out[key] = entry
    return out


def markdown(diagnostics: dict[str, Any], candidates: int) -> str:
    """The per-controller table (dead-end calls as a share of all planning calls)."""

    def pct(value: float | None) -> str:
        return (
            "-"
            if value is None or (isinstance(value, float) and math.isnan(value))
            else f"{value:.0%}"
        )

    lines = [
        f"| controller | calls | mean weight spec / gen / base | competence weight spec / gen / "
        f"base | valid spec / gen / base | AUC of -err spec / gen | lower error right | "
        f"best of {candidates} valid spec / gen | next step feasible spec / gen / base | "
        f"dead-end states (of finished) | calls at dead ends |",
        "|---|---:|---|---|---|---|---:|---|---|---:|---:|",
    ]
    all_calls = sum(e["dead_end"]["calls"] for e in diagnostics.values())
    for key, e in diagnostics.items():
        w, v, a, b = e["mean_weight"], e["valid_rate"], e["error_auc"], e["best_of_n_valid_rate"]
        c = e.get("mean_competence_weight", {})
        n, d = e["next_step_feasible_rate"], e["dead_end"]
        next_step = (
            " / ".join(pct(n.get(name)) for name in (*LEARNED, "base"))
            if e["next_step_probed"]
            else "-"
        )
        dead_share = d["dead_end_calls"] / all_calls if all_calls else None
        base = next((n for n in w if n not in LEARNED), None)
        lines.append(
            f"| {key} | {e['calls']} | {w.get('specialized', 0):.2f} / {w.get('generic', 0):.2f}"
            f" / {w.get(base, 0) if base else 0:.2f} | {c.get('specialized', 0):.2f} / "
            f"{c.get('generic', 0):.2f} / {c.get(base, 0) if base else 0:.2f} | "
            f"{pct(v.get('specialized'))} / "
            f"{pct(v.get('generic'))} / {pct(v.get('base'))} | "
            f"{a.get('specialized') or 0:.2f} / {a.get('generic') or 0:.2f} | "
            f"{pct(e['lower_error_right'])} ({e['disagreements']}) | "
            f"{pct(b.get('specialized'))} / {pct(b.get('generic'))} | {next_step} | "
            f"{pct(d['rate'])} ({d['dead_ends']} / {d['states']}) | {pct(dead_share)} |"
        )
    return "\n".join(lines)


def run(cfg: DictConfig, ctx: RunContext) -> dict[str, Any]:
    """Plan with the probed mixture; write diagnostics.json and diagnostics.md."""
    diag = cfg.diagnose
    seed_everything(ctx.seed, cfg.torch_threads)
    domain = build_domain(cfg)
    mixture = _mixture(cfg, domain)
    draws = int(diag.next_step_probe_draws)
    follow = frozenset(str(name) for name in diag.next_step_controllers) if draws else frozenset()
    probe = ProbingSampler(mixture, int(diag.candidates), int(diag.max_calls), ctx.seed, follow)
    next_step = NextStepProbe(draws, np.random.default_rng([ctx.seed, 41]))
    config = build_planner_config(cfg)
    planner = SeSamEPlanner(domain, config)
    start = time.perf_counter()
    solved, samples, next_step_samples = 0, [], 0
    dead_ends: dict[str, DeadEndCounts] = defaultdict(DeadEndCounts)
    for index in range(int(diag.num_problems)):
        task_rng, plan_rng = problem_rngs(ctx.seed, index, EVAL_STREAM)
        task = domain.sample_task(task_rng)
        result = planner.solve(task, probe, plan_rng)
        solved += result.solved
        samples.append(result.num_samples)
        next_step_samples += next_step.follow(
            planner, mixture.base, task, result, probe.valid_proposals, probe.stats
        )
        per_problem = count_dead_ends(
            result.attempts, config.max_samples_per_step, lambda op: generic_key(domain, op)
        )
        for key, counts in per_problem.items():
            dead_ends[key].add(counts)
    aux_dims = {key: len(mixture.require_bank().norm_for(domain.name, key)) for key in probe.stats}
    diagnostics = report(probe.stats, aux_dims, dead_ends)
    table = markdown(diagnostics, int(diag.candidates))
    Path(ctx.run_dir / "diagnostics.md").write_text(table + "\n")
    summary = {
        "experiment": "diagnose",
        "domain": domain.name,
        "bank_checkpoint": str(diag.bank_checkpoint),
        "num_problems": int(diag.num_problems),
        "num_solved": solved,
        "probed_calls": probe.probed,
        "features": domain.feature_group,
        "max_samples_per_step": config.max_samples_per_step,
        "num_samples": samples,  # planning's, per problem (the next-step probe is not in them)
        "next_step_probe_draws": draws,
        "next_step_controllers": sorted(follow),
        "next_step_probe_samples": next_step_samples,
        "controllers": diagnostics,
        "wall_time_s": time.perf_counter() - start,
        **ctx.identity,
    }
    write_json_atomic(ctx.run_dir / "diagnostics.json", summary)
    log.info("mixture diagnostics on %s:\n%s", domain.name, table)
    log.info("%s", outputs_line(ctx.run_dir, ("diagnostics.md", "diagnostics.json")))
    return summary

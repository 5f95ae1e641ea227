"""Transition records extracted from planning results (docs/architecture.md, "Data")."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tamp_ll.core.interfaces import Domain
from tamp_ll.core.keys import generic_key, specialized_key
from tamp_ll.core.structs import Task
from tamp_ll.planning.sesame import PlanResult


@dataclass(frozen=True)
class TransitionRecord:
    """One sampled step: what was conditioned on, what was proposed, and how it turned out."""

    domain: str
    controller: str  # generic key, e.g. "Place" or "household/Grasp"
    operator_key: str  # specialized key, e.g. "Place[book,shelf]"
    x: np.ndarray  # object features (the sampler's conditioning input)
    phi: np.ndarray  # params (clipped into the box)
    z: np.ndarray  # aux signals of (state, params)
    valid: bool  # the step passed in the simulator with its add effects
    success: bool  # the step is part of a plan that solved the problem
    partial: bool = False  # a step of the longest partial plan of an unsolved problem
    feature_names: tuple[str, ...] = ()  # the controller's feature schema (shared tuple)
    problem: int = -1  # index of the problem in its stream
    distance: float = math.nan  # the domain's single geometric label, where it has one


def records_from_result(
    domain: Domain,
    task: Task,
    result: PlanResult,
    include_failures: bool = True,
    max_other_records: int | None = None,
    rng: np.random.Generator | None = None,
    problem: int = -1,
) -> list[TransitionRecord]:
    """The sampler calls of a planning result as records.

    Positives (steps of the solved plan, or of the longest partial plan of an unsolved
    problem) are always kept. The other calls (valid steps the search backtracked over and
    failed samples, the NSRT classifier's negatives) are kept when `include_failures`, all of
    them or a random subset of at most `max_other_records` (drawn with `rng`).
    """
    in_plan = set(result.plan_attempts) if result.solved else set()
    in_partial = set(result.partial_plan_attempts) if not result.solved else set()
    positives = in_plan | in_partial
    others = [i for i in range(len(result.attempts)) if i not in positives]
    if not include_failures:
        others = []
    elif max_other_records is not None and len(others) > max_other_records:
        chooser = rng if rng is not None else np.random.default_rng(0)
        others = sorted(chooser.choice(others, size=max_other_records, replace=False).tolist())
    keep = sorted(positives | set(others))
    name = task.domain or domain.name
    distance_of = getattr(domain, "aux_distance", None)
    schemas: dict[str, tuple[str, ...]] = {}
    records = []
    for index in keep:
        attempt = result.attempts[index]
        op = attempt.ground_op
        controller = generic_key(domain, op)
        names = schemas.get(op.key)
        if names is None:
            names = schemas[op.key] = tuple(domain.feature_names(op))
        records.append(
            TransitionRecord(
                domain=name,
                controller=controller,
                operator_key=specialized_key(domain, op),
                x=domain.features(attempt.state, op.objects),
                phi=np.asarray(attempt.params, dtype=float),
                z=domain.aux_signals(attempt.state, op, attempt.params),
                valid=attempt.valid,
                success=index in in_plan,
                partial=index in in_partial,
                feature_names=names,
                problem=problem,
                distance=(
                    math.nan
                    if distance_of is None
                    else distance_of(attempt.state, op, attempt.params)
                ),
            )
        )
    return records

"""Transition records extracted from planning results (DESIGN.md §6)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tamp_ll.core.interfaces import Domain
from tamp_ll.core.structs import Task
from tamp_ll.planning.sesame import PlanResult


@dataclass(frozen=True)
class TransitionRecord:
    """One sampled step: what was conditioned on, what was proposed, and how it turned out."""

    domain: str
    controller: str
    operator_key: str  # specialized key, e.g. "Place[book,shelf]"
    x: np.ndarray  # object features (the sampler's conditioning input)
    phi: np.ndarray  # params (clipped into the box)
    z: np.ndarray  # aux signals of (state, params)
    valid: bool  # the step passed in the simulator with its add effects
    success: bool  # the step is part of a plan that solved the problem


def records_from_result(
    domain: Domain, task: Task, result: PlanResult, include_failures: bool = True
) -> list[TransitionRecord]:
    """Every sampler call of a planning result as a record (failed ones optional)."""
    in_plan = set(result.plan_attempts) if result.solved else set()
    name = task.domain or domain.name
    records = []
    for index, attempt in enumerate(result.attempts):
        if not attempt.valid and not include_failures:
            continue
        op = attempt.ground_op
        records.append(
            TransitionRecord(
                domain=name,
                controller=op.controller.name,
                operator_key=op.key,
                x=domain.features(attempt.state, op.objects),
                phi=np.asarray(attempt.params, dtype=float),
                z=domain.aux_signals(attempt.state, op, attempt.params),
                valid=attempt.valid,
                success=index in in_plan,
            )
        )
    return records

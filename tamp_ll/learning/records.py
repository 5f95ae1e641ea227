"""Transition records extracted from planning results (docs/architecture.md, "Data")."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from tamp_ll.core.interfaces import Domain
from tamp_ll.core.keys import generic_key, specialized_key
from tamp_ll.core.structs import Object, Task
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


def kept_calls(
    result: PlanResult,
    include_failures: bool = True,
    max_other_records: int | None = None,
    rng: np.random.Generator | None = None,
) -> tuple[list[int], set[int], set[int]]:
    """(attempts kept as records, in index order; those of the solved plan; those of the
    longest partial plan of an unsolved problem): the positives, and the other calls when
    `include_failures` (a random subset of at most `max_other_records`, drawn with `rng`)."""
    in_plan = set(result.plan_attempts) if result.solved else set()
    in_partial = set(result.partial_plan_attempts) if not result.solved else set()
    positives = in_plan | in_partial
    others = [i for i in range(len(result.attempts)) if i not in positives]
    if not include_failures:
        others = []
    elif max_other_records is not None and len(others) > max_other_records:
        chooser = rng if rng is not None else np.random.default_rng(0)
        others = sorted(chooser.choice(others, size=max_other_records, replace=False).tolist())
    return sorted(positives | set(others)), in_plan, in_partial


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

    The planner samples one step from one state many times, so the kept calls are grouped
    by (state, ground operator): the features are computed once per (state, objects) and
    the aux signals of a group in one `aux_signals_batch` call.
    """
    keep, in_plan, in_partial = kept_calls(result, include_failures, max_other_records, rng)
    name = task.domain or domain.name
    distance_of = getattr(domain, "aux_distance", None)
    attempts = result.attempts
    # Calls from the same state object with the same ground operator object share
    # everything but their params (identity, not equality: cheap, and never wrong).
    groups: dict[tuple[int, int], list[int]] = {}
    for index in keep:
        attempt = attempts[index]
        groups.setdefault((id(attempt.state), id(attempt.ground_op)), []).append(index)
    features: dict[tuple[int, tuple[Object, ...]], np.ndarray] = {}
    schemas: dict[str, tuple[str, ...]] = {}
    records: dict[int, TransitionRecord] = {}
    for members in groups.values():
        first = attempts[members[0]]
        state, op = first.state, first.ground_op
        feature_key = (id(state), op.objects)
        x = features.get(feature_key)
        if x is None:
            x = features[feature_key] = domain.features(state, op.objects)
        names = schemas.get(op.key)
        if names is None:
            names = schemas[op.key] = tuple(domain.feature_names(op))
        controller, operator_key = generic_key(domain, op), specialized_key(domain, op)
        params = [np.asarray(attempts[i].params, dtype=float) for i in members]
        z = domain.aux_signals_batch(state, op, np.stack(params))
        for row, index in enumerate(members):
            attempt = attempts[index]
            records[index] = TransitionRecord(
                domain=name,
                controller=controller,
                operator_key=operator_key,
                x=x.copy(),
                phi=params[row],
                z=z[row],
                valid=attempt.valid,
                success=index in in_plan,
                partial=index in in_partial,
                feature_names=names,
                problem=problem,
                distance=(
                    math.nan if distance_of is None else distance_of(state, op, attempt.params)
                ),
            )
    return [records[index] for index in keep]


# ----- moving records between processes ---------------------------------------------------
_TEXT = ("domain", "controller", "operator_key", "feature_names")
_ARRAYS = ("x", "phi", "z")
_FIELDS = tuple(f.name for f in fields(TransitionRecord))


def pack_records(records: list[TransitionRecord]) -> dict[str, Any] | list[TransitionRecord]:
    """Many records as a few columns (what a worker process sends back): pickling a
    thousand records' small arrays one by one costs more than building them.

    `unpack_records` gives the records back, field for field and bit for bit. Records whose
    arrays are not flat float64 ones stay a list.
    """
    if not records or not all(
        getattr(r, name).dtype == np.float64 and getattr(r, name).ndim == 1
        for r in records
        for name in _ARRAYS
    ):
        return records
    packed: dict[str, Any] = {"count": len(records)}
    for name in _TEXT:
        table: dict[Any, int] = {}
        codes = [table.setdefault(getattr(r, name), len(table)) for r in records]
        packed[name] = (list(table), np.array(codes, dtype=np.int32))
    for name in _ARRAYS:
        rows = [getattr(r, name) for r in records]
        packed[name] = (np.concatenate(rows), np.array([len(a) for a in rows], dtype=np.int64))
    packed["flags"] = np.array([(r.valid, r.success, r.partial) for r in records], dtype=bool)
    packed["problem"] = np.array([r.problem for r in records], dtype=np.int64)
    packed["distance"] = np.array([r.distance for r in records], dtype=np.float64)
    return packed


def unpack_records(packed: dict[str, Any] | list[TransitionRecord]) -> list[TransitionRecord]:
    """The records `pack_records` packed (built as unpickling builds them: no `__init__`)."""
    if isinstance(packed, list):
        return packed
    columns: dict[str, list[Any]] = {}
    for name in _TEXT:
        table, codes = packed[name]
        columns[name] = [table[c] for c in codes.tolist()]
    for name in _ARRAYS:
        flat, sizes = packed[name]
        columns[name] = np.split(flat, np.cumsum(sizes)[:-1])
    for i, name in enumerate(("valid", "success", "partial")):
        columns[name] = packed["flags"][:, i].tolist()
    columns["problem"] = packed["problem"].tolist()
    columns["distance"] = packed["distance"].tolist()
    records = []
    for values in zip(*(columns[name] for name in _FIELDS), strict=True):
        record = object.__new__(TransitionRecord)
        record.__dict__.update(zip(_FIELDS, values, strict=True))
        records.append(record)
    return records

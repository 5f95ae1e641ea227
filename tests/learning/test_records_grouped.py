"""`records_from_result` (features once per state, aux signals in batches) keeps the records,
and packing them for another process (`pack_records`) gives them back bit for bit.

`old_records_from_result` is the row-by-row version it replaced (features, aux signals and
the distance computed anew for every kept call). On solved and failed books and boxes
problems, every field is the same: bit for bit, except the aux signals z, where the domain's
batched form (`aux_signals_batch`, one matrix product for many params) may differ from the
per-row form in the last bit (at most a few 1e-15 here; tests/domains/planar/test_aux_batch.py
pins the two forms to each other).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from tamp_ll.config.loading import load_domain
from tamp_ll.core.keys import generic_key, specialized_key
from tamp_ll.core.seeding import problem_rngs
from tamp_ll.learning.records import (
    TransitionRecord,
    kept_calls,
    pack_records,
    records_from_result,
    unpack_records,
)
from tamp_ll.planning.sesame import PlannerConfig, SeSamEPlanner
from tamp_ll.samplers.uniform import UniformSampler


def old_records_from_result(
    domain, task, result, include_failures=True, max_other_records=None, rng=None, problem=-1
):
    """The records of a result as HEAD computed them (row by row) before batching."""
    # Which calls are kept is shared; what is compared is how each record is built.
    keep, in_plan, in_partial = kept_calls(result, include_failures, max_other_records, rng)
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


EXACT = ("domain", "controller", "operator_key", "valid", "success", "partial",
         "feature_names", "problem")  # fmt: skip
# (domain, budget B, problems): each list has solved and failed problems (uniform, seed 0).
PROBLEMS = {"books": (1000, range(4)), "boxes": (2000, range(3))}


def planned(name: str):
    domain = load_domain(name)
    budget, indices = PROBLEMS[name]
    planner = SeSamEPlanner(domain, PlannerConfig(max_samples_total=budget))
    out = []
    for index in indices:
        task_rng, plan_rng = problem_rngs(0, index, 1)
        task = domain.sample_task(task_rng)
        out.append((index, task, planner.solve(task, UniformSampler(), plan_rng)))
    return domain, out


@pytest.mark.parametrize("name", sorted(PROBLEMS))
def test_grouped_records_equal_the_row_by_row_records(name):
    domain, problems = planned(name)
    assert {result.solved for _, _, result in problems} == {True, False}
    for index, task, result in problems:
        for include_failures, max_other in ((True, None), (True, 50), (False, None)):
            args = (domain, task, result, include_failures, max_other)
            old = old_records_from_result(*args, np.random.default_rng(index), problem=index)
            new = records_from_result(*args, np.random.default_rng(index), problem=index)
            assert len(new) == len(old) > 0
            for a, b in zip(old, new, strict=True):
                for field in EXACT:
                    assert getattr(a, field) == getattr(b, field), field
                for field in ("x", "phi"):
                    assert getattr(a, field).dtype == getattr(b, field).dtype
                    np.testing.assert_array_equal(getattr(a, field), getattr(b, field))
                assert a.z.shape == b.z.shape and a.z.dtype == b.z.dtype
                np.testing.assert_allclose(a.z, b.z, rtol=0, atol=1e-12)
                np.testing.assert_array_equal(a.distance, b.distance)  # nan == nan here
    # Each record owns its feature vector (records of one state do not share an array).
    records = records_from_result(domain, problems[0][1], problems[0][2])
    same_x = [r for r in records if np.array_equal(r.x, records[0].x)]
    assert len(same_x) > 1 and same_x[0].x is not same_x[1].x


def test_packed_records_come_back_bit_for_bit():
    """What a planning worker sends back (experiments/parallel.py: ProblemOutcome)."""
    import pickle

    from tamp_ll.experiments.parallel import ProblemOutcome

    domain, problems = planned("books")
    records = [r for index, task, result in problems[:2]
               for r in records_from_result(domain, task, result, problem=index)]  # fmt: skip
    outcome = ProblemOutcome(0, "books", {"solved": True}, records)
    back = pickle.loads(pickle.dumps(outcome)).transitions
    assert isinstance(pack_records(records), dict) and len(back) == len(records)
    for a, b in zip(records, back, strict=True):
        for field in EXACT:
            assert getattr(a, field) == getattr(b, field), field
            assert type(getattr(a, field)) is type(getattr(b, field)), field
        for field in ("x", "phi", "z"):
            assert getattr(a, field).dtype == getattr(b, field).dtype
            np.testing.assert_array_equal(getattr(a, field), getattr(b, field))
        np.testing.assert_array_equal(a.distance, b.distance)
    odd = [replace(records[0], x=records[0].x.astype(np.float32))]
    assert pack_records(odd) is odd and unpack_records(pack_records([])) == []

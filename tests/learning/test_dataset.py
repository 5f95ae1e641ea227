"""Transition records, the per-key dataset, its npz round trip and atomic appends."""

import numpy as np
import pytest

from tamp_ll.learning.dataset import DatasetError, TransitionDataset, TransitionStore
from tamp_ll.learning.records import TransitionRecord, records_from_result
from tamp_ll.planning import PlannerConfig, SeSamEPlanner
from tests.helpers.toy_domain import InOrderPlanner, ScriptedSampler, ToyDomain

PASS, FAIL = 0.9, 0.1


def toy_result():
    domain = ToyDomain(2)
    planner = SeSamEPlanner(
        domain, PlannerConfig(max_samples_per_step=3), backend=InOrderPlanner(2)
    )
    task = domain.sample_task(np.random.default_rng(0))
    sampler = ScriptedSampler({"s0": [PASS, PASS], "s1": [FAIL, FAIL, FAIL, FAIL, PASS]})
    return domain, task, planner.solve(task, sampler, np.random.default_rng(0))


def test_records_label_valid_success_and_failed_samples():
    domain, task, result = toy_result()
    # Attempts: s0 pass, s1 x3 fail (backtrack), s0 pass, s1 fail, s1 pass.
    records = records_from_result(domain, task, result)
    assert [r.valid for r in records] == [True, False, False, False, True, False, True]
    assert [r.success for r in records] == [False, False, False, False, True, False, True]
    assert not any(r.partial for r in records)
    assert {r.operator_key for r in records} == {"Fill[slot]"} and records[0].controller == "Fill"
    assert records[0].feature_names == ("arg0.value", "arg0.blocked")
    np.testing.assert_array_equal(records[1].x, [0.0, 0.0])  # s1 (value, blocked) before filling
    np.testing.assert_array_equal(records[1].z, [FAIL])
    # Without failures only the plan's steps are kept.
    assert [r.success for r in records_from_result(domain, task, result, False)] == [True, True]
    # At most 2 of the 5 other calls, chosen at random, plus both plan steps.
    some = records_from_result(domain, task, result, True, 2, np.random.default_rng(0))
    assert len(some) == 4 and sum(r.success for r in some) == 2


def test_unsolved_problem_keeps_its_longest_partial_plan():
    domain = ToyDomain(3)
    planner = SeSamEPlanner(
        domain,
        PlannerConfig(max_samples_total=12, max_samples_per_step=3),
        backend=InOrderPlanner(3),
    )
    task = domain.sample_task(np.random.default_rng(0))
    # s0 passes at once, s1 on its second try, s2 never: the search ends at B = 12.
    sampler = ScriptedSampler({"s0": [PASS], "s1": [FAIL, PASS], "s2": [FAIL]})
    result = planner.solve(task, sampler, np.random.default_rng(0))
    assert not result.solved and result.num_samples == 12
    records = records_from_result(domain, task, result, problem=7)
    partial = [r for r in records if r.partial]
    assert [float(r.phi[0]) for r in partial] == [PASS, PASS]  # s0 then s1: two steps deep
    assert not any(r.success for r in records) and {r.problem for r in records} == {7}


def record(key, controller, value, success=True, valid=True, dims=2, names=()):
    return TransitionRecord(
        "toy",
        controller,
        key,
        np.full(dims, value),
        np.array([value]),
        np.array([value, -value]),
        valid,
        success,
        feature_names=names,
    )


def test_pooling_features_of_another_width_is_a_clear_error():
    data = TransitionDataset()
    data.add([record("Pick[a]", "Pick", 1.0, names=("a", "b"))])
    with pytest.raises(DatasetError, match="cannot pool them"):
        data.add([record("Pick[b]", "Pick", 1.0, dims=3, names=("a", "b", "c"))])


def test_dataset_groups_keys_and_pools_generic_views():
    data = TransitionDataset()
    data.add(
        [
            record("Pick[a]", "Pick", 1.0),
            record("Pick[b]", "Pick", 2.0),
            record("Pick[b]", "Pick", 3.0, success=False, valid=False),
            record("Place[a,c]", "Place", 4.0, dims=3),
        ]
    )
    assert data.keys == ["Pick[a]", "Pick[b]", "Place[a,c]"]
    assert data.controllers == ["Pick", "Place"]
    assert data.count("Pick[b]") == 1 and data.count("Pick[b]", "failed") == 1
    pooled = data.select_generic("Pick")
    np.testing.assert_array_equal(pooled["phi"][:, 0], [1.0, 2.0])
    assert data.counts()["Pick[b]"] == {
        "all": 2,
        "valid": 1,
        "success": 1,
        "partial": 0,
        "positive": 1,
        "failed": 1,
    }
    with pytest.raises(DatasetError, match="columns"):
        data.add([record("Pick[a]", "Pick", 1.0, dims=5)])


def test_save_load_round_trip(tmp_path):
    domain, task, result = toy_result()
    data = TransitionDataset()
    data.add(records_from_result(domain, task, result))
    data.save(tmp_path / "data.npz")
    loaded = TransitionDataset.load(tmp_path / "data.npz")
    assert loaded.keys == data.keys and loaded.controller_of == data.controller_of
    for field in ("success", "failed", "all"):
        a, b = data.select("Fill[slot]", field), loaded.select("Fill[slot]", field)
        for name in a:
            np.testing.assert_array_equal(a[name], b[name])


def test_missing_and_corrupt_dataset_files(tmp_path):
    with pytest.raises(DatasetError, match="not found"):
        TransitionDataset.load(tmp_path / "nope.npz")
    bad = tmp_path / "bad.npz"
    bad.write_bytes(b"garbage")
    with pytest.raises(DatasetError, match="corrupt"):
        TransitionDataset.load(bad)


def test_store_appends_chunks_and_a_crash_leaves_earlier_chunks_intact(tmp_path, monkeypatch):
    store = TransitionStore(tmp_path / "store")
    store.append([record("Pick[a]", "Pick", 1.0)])
    store.append([record("Pick[a]", "Pick", 2.0), record("Pick[b]", "Pick", 3.0)])
    assert [p.name for p in store.chunks()] == ["chunk-000000.npz", "chunk-000001.npz"]

    def crash(*args, **kwargs):
        raise OSError("disk full")

    monkeypatch.setattr(np, "savez_compressed", crash)
    with pytest.raises(OSError, match="disk full"):
        store.append([record("Pick[a]", "Pick", 9.0)])
    monkeypatch.undo()
    assert len(store.chunks()) == 2
    assert not list((tmp_path / "store").glob(".*tmp"))  # no half-written leftovers
    merged = store.load()
    np.testing.assert_array_equal(merged.select("Pick[a]")["phi"][:, 0], [1.0, 2.0])
    assert merged.count("Pick[b]") == 1

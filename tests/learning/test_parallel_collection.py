"""Collecting demonstrations over `offline.workers` processes gives the serial data.

Every training problem is seeded by its index, and `planned` keeps a batch's problems in
index order up to the stop (the K-th solved problem, or max_attempts), so the returned
dataset, the cache's manifest (byte for byte) and its chunk files (array for array) do not
depend on the worker count. Planning uses books with a small budget (B = 1000: about 65 ms a
problem, solved and failed ones mixed; the stream's first solved flags are
1 1 0 0 0 0 1 1 0 1) and chunks of 4 problems, so a few problems cross chunk ends.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from hydra import compose, initialize_config_module

from tamp_ll.config.schema import register_schemas
from tamp_ll.experiments import offline
from tamp_ll.experiments.common import container
from tamp_ll.learning import demonstrations
from tamp_ll.learning.dataset import TransitionDataset
from tamp_ll.learning.demonstrations import DemonstrationCache, planned
from tamp_ll.learning.records import TransitionRecord

CHUNK = 4


def study_config(cache_dir: Path, k: int, workers: int, cached: bool):
    register_schemas()
    with initialize_config_module("tamp_ll.conf", version_base="1.3"):
        return compose(
            "config",
            overrides=[
                "experiment=offline",
                "domain=books",
                "planner.max_samples_total=1000",
                f"offline.num_train_problems={k}",
                "offline.max_train_attempts=40",
                f"offline.workers={workers}",
                f"offline.cache_demonstrations={str(cached).lower()}",
                f"aux_norm.cache_dir={cache_dir}",
            ],
        )


def collect(cache_dir: Path, k: int, workers: int, cached: bool):
    cfg = study_config(cache_dir, k, workers, cached)
    return offline.collect(cfg, "books", container(cfg.domain), seed=0)


def arrays(data: TransitionDataset) -> dict[str, np.ndarray]:
    return data.to_arrays()


def assert_same_arrays(a: dict[str, np.ndarray], b: dict[str, np.ndarray]) -> None:
    assert a.keys() == b.keys()
    for name in a:
        assert a[name].dtype == b[name].dtype, name
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)


def cache_folder(root: Path) -> Path:
    (folder,) = (root / "demonstrations").iterdir()
    return folder


@pytest.fixture
def small_chunks(monkeypatch):
    monkeypatch.setattr(demonstrations, "CHUNK_PROBLEMS", CHUNK)


def test_cached_collection_is_the_same_for_one_and_two_workers(tmp_path, small_chunks):
    runs = {}
    for workers in (1, 2):
        root = tmp_path / f"w{workers}"
        # K = 3: the stop (problem 6) falls mid-batch with 2 workers (batches 0-2, 3, 4-5,
        # 6-7); K = 7 then extends the cache from problem 7 (chunks from there) to 16.
        first, first_stats = collect(root, 3, workers, cached=True)
        more, more_stats = collect(root, 7, workers, cached=True)
        folder = cache_folder(root)
        runs[workers] = (first, first_stats, more, more_stats, folder)
    (a1, s1, b1, t1, f1), (a2, s2, b2, t2, f2) = runs[1], runs[2]
    assert s1 == s2 == {"num_solved": 3, "num_attempted": 7, "from_cache": 0}
    assert t1 == t2 == {"num_solved": 7, "num_attempted": 17, "from_cache": 7}
    assert_same_arrays(arrays(a1), arrays(a2))
    assert_same_arrays(arrays(b1), arrays(b2))
    manifest = (f1 / "manifest.json").read_bytes()
    assert manifest == (f2 / "manifest.json").read_bytes()
    chunks = json.loads(manifest)["chunks"]
    assert [(c["first"], c["end"]) for c in chunks] == [(0, 4), (4, 7), (7, 11), (11, 15), (15, 17)]
    assert len(json.loads(manifest)["solved"]) == 17
    for chunk in chunks:
        assert_same_arrays(
            arrays(TransitionDataset.load(f1 / chunk["file"])),
            arrays(TransitionDataset.load(f2 / chunk["file"])),
        )


def test_uncached_collection_is_the_same_for_one_and_two_workers(tmp_path):
    # K = 6: with 2 workers, batches 0-5 and 6-9 solve 5, then 10-11 stops mid-batch at 10.
    one, stats_one = collect(tmp_path, 6, 1, cached=False)
    two, stats_two = collect(tmp_path, 6, 2, cached=False)
    assert stats_one == stats_two == {"num_solved": 6, "num_attempted": 11, "from_cache": 0}
    assert_same_arrays(arrays(one), arrays(two))
    assert not (tmp_path / "demonstrations").exists()


# ----- the batching rule, on a fake stream (no planning) ---------------------------------
SOLVED = [1, 0, 0, 1, 1, 0, 1, 0, 0, 0, 1, 1, 1, 0, 1, 0, 0, 1, 0, 1]


class FakeStream:
    """Solved flags by index, one record per problem; records each batch asked for."""

    def __init__(self) -> None:
        self.batches: list[list[int]] = []

    def __call__(self, indices):
        self.batches.append(list(indices))
        return [(bool(SOLVED[i]), [fake_record(i)]) for i in indices]


def fake_record(index: int) -> TransitionRecord:
    one = np.array([float(index)])
    return TransitionRecord("fake", "C", "C[o]", one, one, one, True, bool(SOLVED[index]),
                            problem=index)  # fmt: skip


@pytest.mark.parametrize("workers", [1, 2, 3, 5])
@pytest.mark.parametrize("needed", [1, 4, 7, 11])  # 11: more than the stream's 9 solves
def test_batches_never_overshoot_the_needed_solves_nor_cross_a_chunk(workers, needed):
    plan = FakeStream()
    out = list(planned(plan, 2, needed, len(SOLVED), workers, chunk=CHUNK))
    serial = []
    solved = 0
    for i in range(2, len(SOLVED)):
        serial.append((i, bool(SOLVED[i]), [fake_record(i)]))
        solved += SOLVED[i]
        if solved == needed:
            break
    assert [(i, ok, r[0].problem) for i, ok, r in out] == [
        (i, ok, r[0].problem) for i, ok, r in serial
    ]
    for batch in plan.batches:
        assert batch == list(range(batch[0], batch[-1] + 1))
        assert (batch[0] - 2) // CHUNK == (batch[-1] - 2) // CHUNK  # within one chunk
    done = 0
    for batch in plan.batches:  # each batch: the solves still needed, at least `workers`
        rest_of_chunk = CHUNK - (batch[0] - 2) % CHUNK
        rest_of_stream = len(SOLVED) - batch[0]  # max_attempts
        assert len(batch) == min(max(needed - done, workers), rest_of_chunk, rest_of_stream)
        done += sum(SOLVED[i] for i in batch)


def test_cache_chunks_follow_the_serial_rule_for_any_batch_size(tmp_path, small_chunks):
    """A cache grown K = 2, 5, 9, then 12 (stopped by max_attempts = 20 at 10 solves): the
    same manifests, chunks and data whatever the batch size."""

    def grow(folder: Path, workers: int) -> list[tuple[bytes, dict[str, np.ndarray]]]:
        cache = DemonstrationCache(folder, {"fake": 1})
        out = []
        for k in (2, 5, 9, 12):
            data, _ = cache.collect(FakeStream(), k, len(SOLVED), workers)
            out.append(((folder / "manifest.json").read_bytes(), arrays(data)))
        return out

    serial = grow(tmp_path / "w1", 1)
    chunks = json.loads(serial[-1][0])["chunks"]
    assert [(c["first"], c["end"]) for c in chunks] == [
        (0, 4), (4, 8), (8, 11), (11, 15), (15, 18), (18, 20),
    ]  # fmt: skip
    for workers in (2, 3, 8):
        for (manifest, data), (manifest_1, data_1) in zip(
            grow(tmp_path / f"w{workers}", workers), serial, strict=True
        ):
            assert manifest == manifest_1
            assert_same_arrays(data, data_1)

"""Demonstrations: plan a seeded stream until K problems are solved, with a nested cache.

The stream of a (domain config, seed) is fixed, so the data of K solved problems is a prefix
of the data of any larger K. The cache keeps every planned problem's records in chunk files
under `outputs/cache/`; a run that needs K reads the prefix up to the K-th solved problem
and plans (and appends) only what the cache does not hold yet. A file lock serializes runs
that share a cache entry (a multirun over K with one seed).

Problems are planned in batches (`planned`), over worker processes where the caller's `plan`
uses them: every problem is seeded by its index alone, and a batch's problems are taken in
index order up to the stop, the rest discarded, so the records, the chunks and the manifest
are the same for any batch size or worker count.
"""

from __future__ import annotations

import fcntl
import json
import os
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tamp_ll.core.io import write_json_atomic
from tamp_ll.learning.dataset import DatasetError, TransitionDataset, TransitionStore
from tamp_ll.learning.records import TransitionRecord

MANIFEST = "manifest.json"
MANIFEST_VERSION = 1
CHUNK_PROBLEMS = 25  # problems per cache chunk file

# Planned problems: the given stream indices, in order -> (solved, its records) of each.
PlanProblems = Callable[[Sequence[int]], list[tuple[bool, list[TransitionRecord]]]]


@dataclass(frozen=True)
class DemonstrationStats:
    """How collecting went."""

    num_solved: int
    num_attempted: int
    from_cache: int  # problems read from the cache rather than planned


def planned(
    plan: PlanProblems,
    start: int,
    needed: int,
    max_attempts: int,
    workers: int = 1,
    chunk: int | None = None,
) -> Iterator[tuple[int, bool, list[TransitionRecord]]]:
    """(index, solved, records) of problems `start`, `start` + 1, ... in order, until
    `needed` of them are solved or index `max_attempts` is reached.

    Each batch is as large as the number of solves still needed (a problem solves at most
    one, so it never plans past the stop), at least `workers`, at most what is left of the
    current `chunk` (chunks of `chunk` problems counted from `start`). Problems of a batch
    past the stop are planned but never yielded.
    """
    index, solved = start, 0
    while solved < needed and index < max_attempts:
        end = min(index + max(needed - solved, workers), max_attempts)
        if chunk is not None:
            end = min(end, index + chunk - (index - start) % chunk)
        batch = list(range(index, end))
        for i, (ok, records) in zip(batch, plan(batch), strict=True):
            yield i, ok, records
            solved += ok
            if solved >= needed:
                return
        index = end


@contextmanager
def _locked(folder: Path) -> Iterator[None]:
    folder.mkdir(parents=True, exist_ok=True)
    fd = os.open(folder / ".lock", os.O_CREAT | os.O_RDWR, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)


class DemonstrationCache:
    """Chunked records of a stream's first N problems, and which of them were solved."""

    def __init__(self, folder: str | Path, meta: dict[str, Any]) -> None:
        self.folder = Path(folder)
        self.meta = meta
        self.store = TransitionStore(self.folder)

    def _manifest(self) -> dict[str, Any]:
        path = self.folder / MANIFEST
        if not path.exists():
            return {"version": MANIFEST_VERSION, "meta": self.meta, "solved": [], "chunks": []}
        try:
            manifest = json.loads(path.read_text())
        except (OSError, ValueError) as exc:
            raise DatasetError(f"corrupt demonstration cache {path}: {exc}") from exc
        if manifest.get("version") != MANIFEST_VERSION or manifest.get("meta") != self.meta:
            raise DatasetError(
                f"demonstration cache {self.folder} was written with other settings; delete it"
            )
        return manifest

    def collect(
        self, plan: PlanProblems, num_solved: int, max_attempts: int, workers: int = 1
    ) -> tuple[TransitionDataset, DemonstrationStats]:
        """Records of the stream's problems up to the `num_solved`-th solved one.

        What is not cached is planned in batches of at least `workers` problems, none
        crossing a chunk's end (`planned`); chunks and manifest do not depend on `workers`.
        """
        with _locked(self.folder):
            manifest = self._manifest()
            solved_flags: list[bool] = list(manifest["solved"])
            cached = len(solved_flags)
            pending: list[TransitionRecord] = []
            first = index = cached
            needed = num_solved - sum(solved_flags)
            stream = planned(plan, cached, needed, max_attempts, workers, CHUNK_PROBLEMS)
            for problem, solved, records in stream:
                solved_flags.append(solved)
                pending += records
                index = problem + 1
                if index - first == CHUNK_PROBLEMS or sum(solved_flags) >= num_solved:
                    self._append(manifest, pending, first, index, solved_flags)
                    pending, first = [], index
            if pending or first < index:
                self._append(manifest, pending, first, index, solved_flags)
        count, attempted = 0, 0
        for attempted, solved in enumerate(solved_flags, start=1):
            count += solved
            if count == num_solved or attempted == max_attempts:
                break
        else:
            attempted = len(solved_flags)
        data = self._load_prefix(manifest, attempted)
        stats = DemonstrationStats(count, attempted, min(cached, attempted))
        return data, stats

    def _append(
        self,
        manifest: dict[str, Any],
        records: list[TransitionRecord],
        first: int,
        end: int,
        solved_flags: list[bool],
    ) -> None:
        """A chunk file for problems [first, end), then the manifest (both atomic)."""
        chunk = self.store.append(records) if records else None
        manifest["chunks"].append(
            {"file": chunk.name if chunk else None, "first": first, "end": end}
        )
        manifest["solved"] = solved_flags[:end]
        write_json_atomic(self.folder / MANIFEST, manifest)

    def _load_prefix(self, manifest: dict[str, Any], num_problems: int) -> TransitionDataset:
        data = TransitionDataset()
        for chunk in manifest["chunks"]:
            if chunk["first"] >= num_problems or chunk["file"] is None:
                continue
            part = TransitionDataset.load(self.folder / chunk["file"])
            data.extend(part if chunk["end"] <= num_problems else part.problems_below(num_problems))
        return data

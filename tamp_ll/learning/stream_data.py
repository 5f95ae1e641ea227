"""A lifelong run's own data as an offline training set (`offline.train_from`).

The records a stream stored for one domain (every problem of that domain's block: its plans,
partial plans and kept failures) replace the uniform sampler's demonstrations, so a bank can
be fitted with the offline recipe on exactly what the stream learned from. That separates
what the stream's data allow from what its update schedule makes of them (issue 32).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from tamp_ll.learning.dataset import DatasetError, TransitionDataset

STORE, METRICS, RUN = "store", "metrics.jsonl", "run.json"


class StreamDataError(ValueError):
    """A run directory that is not a finished lifelong run with its store."""


def stream_run(run_dir: Path) -> dict[str, Any]:
    """The run.json of a finished lifelong run that kept its store (StreamDataError if not)."""
    record_path = run_dir / RUN
    if not record_path.is_file():
        raise StreamDataError(f"{run_dir} has no {RUN}: not a tamp_ll run directory")
    try:
        record = json.loads(record_path.read_text())
    except (OSError, ValueError) as exc:
        raise StreamDataError(f"cannot read {record_path}: not valid JSON") from exc
    config = record.get("config") if isinstance(record, dict) else None
    if not isinstance(config, dict) or config.get("lifelong") is None:
        raise StreamDataError(f"{run_dir} is not an experiment=lifelong run")
    if record.get("status") != "finished":
        raise StreamDataError(f"{run_dir} has not finished (status {record.get('status')!r})")
    if not (run_dir / STORE).is_dir() or not (run_dir / METRICS).is_file():
        raise StreamDataError(f"{run_dir} has no {STORE}/ or {METRICS}: its data are gone")
    return record


def stream_problems(run_dir: Path) -> list[dict[str, Any]]:
    """(index, domain, solved) of every problem the run planned, from its metrics."""
    out = []
    for number, line in enumerate((run_dir / METRICS).read_text().splitlines(), start=1):
        try:
            record = json.loads(line)
            out.append({k: record[k] for k in ("index", "domain", "solved")})
        except (ValueError, KeyError, TypeError) as exc:
            raise StreamDataError(f"{run_dir / METRICS} line {number} is not a record") from exc
    return out


def stream_training_data(run_dir: Path, domain: str) -> tuple[TransitionDataset, dict[str, int]]:
    """Every stored record of one domain of the run, and (solved, attempted) counts."""
    problems = [p for p in stream_problems(run_dir) if p["domain"] == domain]
    if not problems:
        raise StreamDataError(f"{run_dir} planned no {domain} problem")
    data = TransitionDataset()
    for problem in problems:
        path = run_dir / STORE / f"problem-{int(problem['index']):06d}.npz"
        try:
            data.extend(TransitionDataset.load(path))
        except (OSError, DatasetError, ValueError) as exc:
            raise StreamDataError(f"cannot read {path}: {exc}") from exc
    solved = sum(bool(p["solved"]) for p in problems)
    return data, {"num_solved": solved, "num_attempted": len(problems), "from_cache": 0}

"""The lifelong stream's resumable state: counters, the workspace (bank files, the problem
store, the logs) and the JSON-lines logs a resume cuts back to what the state committed."""

from __future__ import annotations

import json
import os
import signal
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from tamp_ll.config.loading import ConfigError
from tamp_ll.core.io import atomic_path, write_json_atomic
from tamp_ll.experiments.verify import DOMAINS_FILE, PLANS_FILE
from tamp_ll.learning.dataset import ProblemStore
from tamp_ll.models.bank import ModelBank

STATE_FILE = "state.json"
CURVES_FILE = "fit_curves.jsonl"  # in workspace/: one line per update, {cycle, curves}
FAULT_ENV = "TAMP_LL_FAULT"  # test hook: SIGKILL this process at a named point


def fault_point(name: str) -> None:
    """Kill the process here if the test hook asks for it (crash-and-resume tests)."""
    if os.environ.get(FAULT_ENV) == name:
        os.kill(os.getpid(), signal.SIGKILL)


@dataclass
class StreamState:
    """Where the stream stands; saved atomically after every problem and update."""

    problems_done: int = 0
    updates_done: int = 0
    forgetting_done: int = 0  # forgetting.jsonl lines written
    cumulative_samples: int = 0
    cumulative_solved: int = 0
    bank_file: str | None = None
    train_s: float = 0.0  # wall clock of the model updates
    planning_s: float = 0.0  # the problems' own planning times, summed over workers
    planning_wall_s: float = 0.0  # wall clock of planning (less than planning_s with workers)
    extra: dict[str, Any] = field(default_factory=dict)


class Workspace:
    """The run's resumable state: counters, the current bank, the problem store, the logs."""

    def __init__(self, run_dir: Path) -> None:
        self.run_dir = run_dir
        self.folder = run_dir / "workspace"
        self.folder.mkdir(parents=True, exist_ok=True)
        self.store = ProblemStore(run_dir / "store")
        self.metrics = run_dir / "metrics.jsonl"
        self.cycles = run_dir / "cycles.jsonl"
        self.forgetting = run_dir / "forgetting.jsonl"
        self.plans = run_dir / PLANS_FILE  # one line per solved stream problem
        # Every update's whole loss curves, so that a resumed run's logger starts complete
        # (cycles.jsonl keeps only each curve's first and final epoch).
        self.curves = self.folder / CURVES_FILE

    def load_state(self) -> StreamState:
        """The saved state (a fresh one for a new run)."""
        path = self.folder / STATE_FILE
        if not path.exists():
            return StreamState()
        return read_state(path)

    def save_state(self, state: StreamState) -> None:
        """Atomically."""
        write_json_atomic(self.folder / STATE_FILE, state.__dict__)

    def save_bank(self, bank: ModelBank, updates_done: int) -> str:
        """A new bank file for this many updates (the previous one is kept until committed)."""
        import torch

        name = f"bank-{updates_done:04d}.pt"
        with atomic_path(self.folder / name) as tmp:
            torch.save(bank.state(), tmp)
            fault_point(f"bank-written:{updates_done - 1}")
        return name

    def record_domains(self, nodes: dict[str, dict[str, Any]]) -> None:
        """Write domains.json once; a resume whose domain configs changed is refused."""
        path = self.run_dir / DOMAINS_FILE
        current = json.loads(json.dumps(nodes))
        if path.exists():
            if json.loads(path.read_text()) != current:
                raise ConfigError(
                    f"the domain configs differ from those in {path}: a resumed run plans "
                    "in the worlds it started with (start a new run instead)"
                )
            return
        write_json_atomic(path, current)

    def drop_old_banks(self, keep: str | None) -> None:
        """Delete bank files other than the committed one, and half-written ones."""
        for path in [*self.folder.glob("bank-*.pt"), *self.folder.glob(".bank-*.tmp")]:
            if path.name != keep:
                path.unlink()

    def restore(self, state: StreamState) -> None:
        """Cut every log and the store back to what `state` committed."""
        self.store.truncate(state.problems_done)
        truncate_jsonl(self.metrics, state.problems_done)
        truncate_jsonl(self.cycles, state.updates_done)
        truncate_jsonl(self.forgetting, state.forgetting_done)
        truncate_jsonl(self.plans, state.cumulative_solved)
        keep_cycles_below(self.curves, state.updates_done)
        self.drop_old_banks(state.bank_file)

    def committed_curves(self) -> list[dict[str, Any]]:
        """The fit curves of the committed updates (what the file has of them: a run begun
        before curves were kept has none of its earlier updates')."""
        return complete_records(self.curves)


def read_state(path: Path) -> StreamState:
    """A saved state.json; a garbage or foreign one is a ConfigError naming the file."""
    try:
        fields = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise ConfigError(f"resume=true: {path} is not readable JSON (a corrupt state)") from exc
    names = set(StreamState.__dataclass_fields__)
    if not isinstance(fields, dict) or set(fields) != names:
        raise ConfigError(f"resume=true: {path} is not a lifelong stream state")
    state = StreamState(**fields)
    counters = [getattr(state, n) for n in ("problems_done", "updates_done", "forgetting_done")]
    counters += [state.cumulative_samples, state.cumulative_solved]
    if not all(isinstance(c, int) and not isinstance(c, bool) and c >= 0 for c in counters):
        raise ConfigError(f"resume=true: {path} holds counters that are not counts")
    if not isinstance(state.extra, dict) or not isinstance(state.bank_file, str | None):
        raise ConfigError(f"resume=true: {path} is not a lifelong stream state")
    return state


def complete_records(path: Path) -> list[dict[str, Any]]:
    """The complete JSON lines of a log, up to the first torn or unreadable one."""
    if not path.exists():
        return []
    out = []
    for line in path.read_text().splitlines(keepends=True):
        try:
            record = json.loads(line) if line.endswith("\n") else None
        except ValueError:
            record = None
        if not isinstance(record, dict):
            break
        out.append(record)
    return out


def truncate_jsonl(path: Path, keep: int) -> None:
    """Keep the first `keep` complete lines of a JSON-lines file (a torn last line goes)."""
    if not path.exists():
        return
    lines = [ln for ln in path.read_text().splitlines(keepends=True) if ln.endswith("\n")]
    if len(lines) != keep or path.stat().st_size != sum(len(ln) for ln in lines):
        with path.open("w") as f:
            f.writelines(lines[:keep])


def keep_cycles_below(path: Path, cycles: int) -> None:
    """Keep the complete lines of a per-update log whose `cycle` is below `cycles`."""
    if not path.exists():
        return
    kept = [r for r in complete_records(path) if r.get("cycle", cycles) < cycles]
    text = "".join(json.dumps(r, sort_keys=True) + "\n" for r in kept)
    if path.read_text() != text:
        with atomic_path(path) as tmp:
            tmp.write_text(text)


def append_jsonl(path: Path, record: dict[str, Any]) -> None:
    with path.open("a") as f:
        f.write(json.dumps(record, sort_keys=True) + "\n")
        f.flush()
        os.fsync(f.fileno())

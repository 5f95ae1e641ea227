"""One run per directory: claiming, locking and recording the status of a run directory.

A run directory holds exactly one run. Its `run.json` names the run (id, seed, experiment,
the overrides it was started with, a hash of its resolved config) and its status; `.lock` is
held with `flock` for as long as a process writes there. Starting a run in a directory that
holds another is refused, unless it is an explicit `resume=true` of that same run.
"""

from __future__ import annotations

import errno
import fcntl
import hashlib
import json
import os
import subprocess
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from tamp_ll.config.run_id import process_run_id
from tamp_ll.core.io import write_json_atomic

RUN_FILE = "run.json"
LOCK_FILE = ".lock"
# Keys that do not change what a run computes (a resume may differ in them).
NON_SEMANTIC_KEYS = ("resume", "progress", "hydra")
STATUSES = ("running", "finished", "interrupted", "failed")


class RunDirError(ValueError):
    """A run directory that cannot be used for this run."""


def config_hash(config: dict[str, Any]) -> str:
    """A stable hash of a resolved config without its non-semantic keys."""
    kept = {k: v for k, v in config.items() if k not in NON_SEMANTIC_KEYS}
    return hashlib.sha256(json.dumps(kept, sort_keys=True, default=str).encode()).hexdigest()[:16]


def _differences(old: dict[str, Any], new: dict[str, Any], prefix: str = "") -> list[str]:
    keys = sorted(set(old) | set(new))
    out = []
    for key in keys:
        name = f"{prefix}{key}"
        if key in NON_SEMANTIC_KEYS and not prefix:
            continue
        a, b = old.get(key), new.get(key)
        if isinstance(a, dict) and isinstance(b, dict):
            out += _differences(a, b, f"{name}.")
        elif a != b:
            out.append(name)
    return out


@dataclass
class RunClaim:
    """A run directory this process holds (the lock stays held until `release`)."""

    path: Path
    run_id: str
    resumed: bool
    lock_fd: int
    record: dict[str, Any] = field(default_factory=dict)

    def set_status(self, status: str, **extra: Any) -> None:
        """Record the run's status in run.json (atomically)."""
        self.record.update(status=status, updated=time.strftime("%Y-%m-%dT%H:%M:%S"), **extra)
        write_json_atomic(self.path / RUN_FILE, self.record)

    def release(self) -> None:
        """Let go of the lock."""
        if self.lock_fd >= 0:
            os.close(self.lock_fd)
            self.lock_fd = -1


def _lock(path: Path) -> int:
    fd = os.open(path / LOCK_FILE, os.O_CREAT | os.O_RDWR, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError as exc:
        os.close(fd)
        if exc.errno in (errno.EAGAIN, errno.EACCES, errno.EWOULDBLOCK):
            raise RunDirError(f"run dir {path} is in use by another running process") from exc
        raise
    return fd


def prepare_dir(path: Path) -> None:
    """Create the directory (and parents) or explain in one line why it cannot be used."""
    if path.exists() and not path.is_dir():
        raise RunDirError(f"run dir {path} exists and is not a directory")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise RunDirError(f"cannot create run dir {path}: {exc.strerror}") from exc
    if not os.access(path, os.W_OK | os.X_OK):
        raise RunDirError(f"run dir {path} is not writable")


def claim(
    path: str | Path,
    config: dict[str, Any],
    experiment: str,
    seed: int,
    overrides: list[str],
    resume: bool = False,
    resumable: bool = False,
    hydra_files: tuple[str, ...] = (),
    before_resume: Callable[[], None] | None = None,
) -> RunClaim:
    """Take a run directory for a new run, or for resuming the run it holds.

    `hydra_files` are names Hydra itself wrote there before the job started (a multirun
    job's `.hydra/` and log), which do not make the directory someone else's.
    `before_resume` checks what a resume would continue from, with the lock held and before
    run.json changes (its errors leave the directory as it was).
    """
    path = Path(path)
    prepare_dir(path)
    ignored = {LOCK_FILE, *hydra_files}
    if not (path / RUN_FILE).exists():
        # Someone else's files: refuse without writing anything (not even the lock file).
        foreign = sorted(p.name for p in path.iterdir() if p.name not in ignored)
        if foreign:
            if resume:
                raise RunDirError(f"resume=true: run dir {path} holds no run to resume")
            raise RunDirError(
                f"run dir {path} is not empty ({', '.join(foreign[:3])}) and holds no tamp_ll "
                "run; choose another hydra.run.dir"
            )
    try:
        fd = _lock(path)
    except OSError as exc:
        raise RunDirError(f"cannot lock run dir {path}: {exc.strerror}") from exc
    try:
        record_path = path / RUN_FILE
        digest = config_hash(config)
        old: Any = None
        if record_path.exists():
            try:
                old = json.loads(record_path.read_text())
            except (OSError, ValueError) as exc:
                raise RunDirError(f"run dir {path} has an unreadable {RUN_FILE}") from exc
            if not isinstance(old, dict):
                raise RunDirError(f"run dir {path} has an unreadable {RUN_FILE}")
            stale = old.get("status") == "running"  # we hold the lock: its writer is gone
            if stale and not resume and never_started(path, ignored):
                old = None  # interrupted before it wrote anything: this run takes it over
            elif not resume:
                status = "running, but its process is gone" if stale else old.get("status")
                raise RunDirError(
                    f"run dir {path} already holds run {old.get('run_id')} "
                    f"({status}); pass resume=true to continue it, or choose "
                    "another hydra.run.dir"
                )
        if old is not None:
            if not resumable:
                raise RunDirError(f"experiment={experiment} cannot resume a run")
            if old.get("config_hash") != digest:
                changed = _differences(old.get("config", {}), config)
                raise RunDirError(
                    f"resume=true: the config differs from the run in {path} "
                    f"(changed: {', '.join(changed[:5]) or 'unknown'})"
                )
            if before_resume is not None:
                before_resume()  # the experiment's checks of what it resumes, lock held
            claim_ = RunClaim(path, str(old["run_id"]), True, fd, old)
            # The process that writes here now (the killed one's pid is stale).
            claim_.set_status(
                "running",
                pid=os.getpid(),
                resumed_at=time.strftime("%Y-%m-%dT%H:%M:%S"),
                resumed_code=code_version(),  # the code that continues it (`code`: started it)
            )
            return claim_
        if resume:
            raise RunDirError(f"resume=true: run dir {path} holds no run to resume")
        record = {
            "run_id": process_run_id(),
            "experiment": experiment,
            "seed": seed,
            "overrides": overrides,
            "config_hash": digest,
            "config": config,
            "pid": os.getpid(),
            "python_hash_seed": os.environ.get("PYTHONHASHSEED"),  # skeletons depend on it
            "code": code_version(),
            "started": time.strftime("%Y-%m-%dT%H:%M:%S"),
        }
        claim_ = RunClaim(path, record["run_id"], False, fd, record)
        claim_.set_status("running")
        return claim_
    except BaseException:
        os.close(fd)
        raise


def code_version() -> dict[str, Any]:
    """The code a run ran: the package version and, in a git checkout, its commit and
    whether the tree had uncommitted changes (None outside a checkout: an installed copy)."""
    from importlib.metadata import PackageNotFoundError, version

    package = Path(__file__).resolve().parents[1]
    try:
        installed: str | None = version("tamp_ll")
    except PackageNotFoundError:
        installed = None
    commit, dirty = None, None
    try:
        git = ["git", "-C", str(package)]
        top = subprocess.run([*git, "rev-parse", "--show-toplevel"], **_QUIET).stdout.strip()
        if top and (Path(top) / "tamp_ll").resolve() == package:  # the package's own repo
            commit = subprocess.run([*git, "rev-parse", "HEAD"], **_QUIET).stdout.strip() or None
            status = subprocess.run([*git, "status", "--porcelain", "--", "."], **_QUIET)
            dirty = bool(status.stdout.strip()) if status.returncode == 0 else None
    except (OSError, subprocess.SubprocessError):
        pass  # no git: the version alone
    return {"version": installed, "commit": commit, "dirty": dirty}


_QUIET: dict[str, Any] = {"capture_output": True, "text": True, "timeout": 10, "check": False}


def never_started(path: Path, ignored: set[str]) -> bool:
    """Whether a run directory holds nothing but its run.json and Hydra's start-up files."""
    return all(
        p.name in ignored or p.name in (RUN_FILE, ".hydra", "run.log") for p in path.iterdir()
    )


def read_status(path: str | Path) -> dict[str, Any] | None:
    """The run.json of a run directory, or None."""
    record = Path(path) / RUN_FILE
    if not record.exists():
        return None
    try:
        return json.loads(record.read_text())
    except (OSError, ValueError):
        return None

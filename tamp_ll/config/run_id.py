"""The run id: a short random id per run, in default run directories and every record."""

from __future__ import annotations

import secrets

_PROCESS_RUN_ID: str | None = None


def process_run_id() -> str:
    """A random id for runs started by this process (the `${run_id:}` resolver)."""
    global _PROCESS_RUN_ID
    if _PROCESS_RUN_ID is None:
        _PROCESS_RUN_ID = secrets.token_hex(3)
    return _PROCESS_RUN_ID


def reset_process_run_id() -> None:
    """Draw a new id for the next run of this process (multirun jobs in one process)."""
    global _PROCESS_RUN_ID
    _PROCESS_RUN_ID = None

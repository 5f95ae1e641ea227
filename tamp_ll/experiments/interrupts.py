"""Ctrl-C and SIGTERM as a `KeyboardInterrupt` that is never lost in a native callback.

pymunk runs its space queries' Python callbacks from C through cffi, and cffi prints and
drops any exception raised inside them: a Ctrl-C landing in a query callback, which is
where a planar run spends much of its time, would be swallowed and the run would go on.
So the handler defers an interrupt that arrives inside such a callback, and raises it on
the first bytecode after the callback returns (re-checked every `RETRY_S` by SIGALRM).
"""

from __future__ import annotations

import signal
import sys
from types import FrameType

# Modules whose functions C calls back; an exception raised in them is dropped by cffi.
NATIVE_CALLBACK_MODULES = ("pymunk._callbacks",)
RETRY_S = 0.001
_deferred: list[int] = []  # the signal whose interrupt waits for the callback to return


def in_native_callback(frame: FrameType | None) -> bool:
    """Whether `frame`, or a frame below it, runs in a native callback module."""
    files = {
        module.__file__
        for name in NATIVE_CALLBACK_MODULES
        if (module := sys.modules.get(name)) is not None and module.__file__
    }
    while frame is not None and files:
        if frame.f_code.co_filename in files:
            return True
        frame = frame.f_back
    return False


def raise_interrupt(signum: int, frame: FrameType | None) -> None:
    """Raise `KeyboardInterrupt` now, or as soon as the running native callback returns."""
    if in_native_callback(frame):
        _deferred[:] = [signum]
        signal.setitimer(signal.ITIMER_REAL, RETRY_S)
        return
    _deferred.clear()
    raise KeyboardInterrupt(f"signal {signum}")


def _retry_deferred(signum: int, frame: FrameType | None) -> None:
    if _deferred:
        raise_interrupt(_deferred[0], frame)


def install_signal_handlers() -> None:
    """Ctrl-C and SIGTERM (what Slurm sends) both raise `KeyboardInterrupt`, never lost."""
    signal.signal(signal.SIGALRM, _retry_deferred)
    for signum in (signal.SIGINT, signal.SIGTERM):
        signal.signal(signum, raise_interrupt)

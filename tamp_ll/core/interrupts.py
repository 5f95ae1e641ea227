"""Ctrl-C and SIGTERM as a `KeyboardInterrupt` that is never lost.

A signal only records itself as *pending*; the interrupt is raised where raising is safe.
pymunk runs Python code from C through cffi (its query callbacks, and the destructors
`ffi.gc` calls whenever the collector frees a space, body or shape), and cffi prints and
drops any exception raised there: a run would go on after a Ctrl-C. So:

- inside `deferred()` (planning: the planar and household worlds, where those callbacks
  run all the time) the handler never raises; `check()`, called at safe points (every
  sampler call, between problems), raises the pending interrupt;
- elsewhere it raises at once, unless pymunk code is on the stack, where it retries every
  `RETRY_S` (SIGALRM) until it is not;
- the pending flag stays set once raised, so an interrupt dropped anyway (a destructor run
  by the collector outside pymunk's frames) is raised again at the next `check()`;
- a second signal while one is pending raises at once, wherever the run is (Ctrl-C twice).
"""

from __future__ import annotations

import signal
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from types import FrameType

# Packages whose Python code C calls back (cffi drops exceptions raised there).
NATIVE_CALLBACK_PACKAGES = ("pymunk",)
RETRY_S = 0.001
SIGNALS = (signal.SIGINT, signal.SIGTERM)  # Ctrl-C, and what Slurm and `kill` send


class _State:
    """The process's pending signal and how deep it is in deferred regions."""

    pending: int | None = None
    signals: int = 0  # signals received since the last reset
    depth: int = 0


_state = _State()


def _native_files() -> tuple[str, ...]:
    folders = []
    for name in NATIVE_CALLBACK_PACKAGES:
        module = sys.modules.get(name)
        if module is not None and module.__file__:
            folders.append(module.__file__.rsplit("/", 1)[0] + "/")
    return tuple(folders)


def in_native_callback(frame: FrameType | None) -> bool:
    """Whether `frame`, or a frame below it, runs code of a package C calls back."""
    folders = _native_files()
    while frame is not None and folders:
        if frame.f_code.co_filename.startswith(folders):
            return True
        frame = frame.f_back
    return False


def _interrupt() -> KeyboardInterrupt:
    return KeyboardInterrupt(f"signal {_state.pending}")


def on_signal(signum: int, frame: FrameType | None) -> None:
    """The handler: record the signal; raise now only where raising cannot be lost."""
    _state.signals += 1
    forced = _state.pending is not None  # a second signal: raise wherever we are
    _state.pending = signum
    if not forced and _state.depth > 0:
        return  # the next check() raises it
    if not forced and in_native_callback(frame):
        signal.setitimer(signal.ITIMER_REAL, RETRY_S)
        return
    signal.setitimer(signal.ITIMER_REAL, 0)
    raise _interrupt()


def _retry(signum: int, frame: FrameType | None) -> None:
    if _state.pending is None or _state.depth > 0:
        return
    if in_native_callback(frame):
        signal.setitimer(signal.ITIMER_REAL, RETRY_S)
        return
    raise _interrupt()


def pending() -> int | None:
    """The signal waiting to be raised, if any."""
    return _state.pending


def check() -> None:
    """A safe point: raise the pending interrupt, if there is one."""
    if _state.pending is not None:
        raise _interrupt()


@contextmanager
def deferred() -> Iterator[None]:
    """A region where signals wait for `check()` (code that runs native callbacks)."""
    _state.depth += 1
    try:
        yield
    finally:
        _state.depth -= 1
    if _state.depth == 0:
        check()


def reset() -> None:
    """Forget a pending interrupt (tests and the stress script; a run never resets)."""
    signal.setitimer(signal.ITIMER_REAL, 0)
    _state.pending = None
    _state.signals = 0


def install_signal_handlers() -> None:
    """Ctrl-C and SIGTERM both become a `KeyboardInterrupt` raised at a safe point."""
    signal.signal(signal.SIGALRM, _retry)
    for signum in SIGNALS:
        signal.signal(signum, on_signal)

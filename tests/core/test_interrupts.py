"""Ctrl-C and SIGTERM are never lost: deferred in native callbacks and planning, raised later."""

import signal
import sys
import time
from pathlib import Path

import pymunk
import pytest

from tamp_ll.core import interrupts


@pytest.fixture
def handlers():
    saved = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM, signal.SIGALRM)}
    interrupts.reset()
    interrupts.install_signal_handlers()
    yield
    interrupts.reset()
    for signum, handler in saved.items():
        signal.signal(signum, handler)


def overlapping_space() -> tuple[pymunk.Space, pymunk.Shape]:
    space = pymunk.Space()
    for x in range(5):
        body = pymunk.Body(body_type=pymunk.Body.STATIC)
        body.position = (x, 0)
        space.add(body, pymunk.Poly.create_box(body, (1, 1)))
    probe = pymunk.Poly.create_box(pymunk.Body(body_type=pymunk.Body.KINEMATIC), (20, 3))
    return space, probe


def interrupt_inside_the_callback(monkeypatch, signum: int) -> list[int]:
    """Make the next query callback receive `signum`; returns the callbacks run so far."""
    calls: list[int] = []
    original = pymunk.contact_point_set.ContactPointSet._from_cp

    def from_cp(points):
        calls.append(1)
        if len(calls) == 1:
            signal.raise_signal(signum)  # handled on the next bytecode: inside the callback
        return original(points)

    monkeypatch.setattr(pymunk.contact_point_set.ContactPointSet, "_from_cp", from_cp)
    return calls


def pymunk_function(body: str):
    """A function whose code lives in pymunk's folder (as its cffi destructors' code does)."""
    folder = Path(pymunk.__file__).parent
    namespace: dict = {"signal": signal}
    exec(compile(f"def destructor(signum):\n{body}", str(folder / "fake.py"), "exec"), namespace)
    return namespace["destructor"]


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_an_interrupt_in_a_query_callback_is_raised_after_it(handlers, monkeypatch, signum):
    space, probe = overlapping_space()
    calls = interrupt_inside_the_callback(monkeypatch, signum)
    hits = None
    with pytest.raises(KeyboardInterrupt, match=f"signal {signum}"):
        hits = space.shape_query(probe)  # the callbacks all complete ...
        time.sleep(1.0)  # ... and the deferred interrupt lands here
    assert hits is not None and len(hits) == 5 and len(calls) == 5


def test_an_interrupt_in_a_destructor_is_raised_after_it(handlers):
    # cffi runs pymunk's destructors (spacefree, freebody, shapefree) from C at any
    # collection; an exception raised in one is dropped, and the space half freed.
    destructor = pymunk_function("    signal.raise_signal(signum)\n    return 'completed'\n")
    result = None
    with pytest.raises(KeyboardInterrupt, match="signal 15"):
        result = destructor(signal.SIGTERM)
        time.sleep(1.0)
    assert result == "completed"


def test_without_the_handlers_cffi_drops_the_interrupt(monkeypatch):
    # Why the handlers exist: Python's own Ctrl-C handler raises inside the callback,
    # where cffi reports the exception as unraisable and drops it; the query goes on.
    dropped: list[type] = []
    monkeypatch.setattr(sys, "unraisablehook", lambda info: dropped.append(info.exc_type))
    saved = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        space, probe = overlapping_space()
        interrupt_inside_the_callback(monkeypatch, signal.SIGINT)
        hits = space.shape_query(probe)
        time.sleep(0.01)
    finally:
        signal.signal(signal.SIGINT, saved)
    assert dropped == [KeyboardInterrupt]
    assert len(hits) == 4  # the callback that received it lost its hit: no error anywhere


def test_an_interrupt_outside_callbacks_is_raised_at_once(handlers):
    with pytest.raises(KeyboardInterrupt, match="signal 2"):
        signal.raise_signal(signal.SIGINT)
        pytest.fail("not raised at once")


def test_in_a_deferred_region_only_a_safe_point_raises(handlers):
    reached = []
    with pytest.raises(KeyboardInterrupt, match="signal 2"):
        with interrupts.deferred():
            signal.raise_signal(signal.SIGINT)
            time.sleep(0.05)
            reached.append("after the signal")
            assert interrupts.pending() == signal.SIGINT
            interrupts.check()
            reached.append("after the safe point")
    assert reached == ["after the signal"]


def test_leaving_a_deferred_region_raises_what_it_deferred(handlers):
    with pytest.raises(KeyboardInterrupt, match="signal 15"):
        with interrupts.deferred():
            with interrupts.deferred():
                signal.raise_signal(signal.SIGTERM)
            time.sleep(0.05)  # the inner exit is no safe point: the outer region still runs
        pytest.fail("not raised on leaving the region")


def test_a_dropped_interrupt_is_raised_again_at_the_next_safe_point(handlers):
    try:
        signal.raise_signal(signal.SIGINT)
    except KeyboardInterrupt:
        pass  # what cffi does to an exception raised in a callback it runs
    with pytest.raises(KeyboardInterrupt):
        interrupts.check()


def test_a_second_signal_raises_even_in_a_deferred_region(handlers):
    with pytest.raises(KeyboardInterrupt):
        with interrupts.deferred():
            signal.raise_signal(signal.SIGINT)
            signal.raise_signal(signal.SIGINT)  # Ctrl-C twice: raised here
            pytest.fail("the second signal was not raised at once")

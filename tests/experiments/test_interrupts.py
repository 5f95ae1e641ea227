"""A Ctrl-C inside a pymunk query callback is raised after the callback, not dropped."""

import signal
import time

import pymunk
import pytest

from tamp_ll.experiments import interrupts


@pytest.fixture
def handlers():
    saved = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM, signal.SIGALRM)}
    interrupts.install_signal_handlers()
    yield
    signal.setitimer(signal.ITIMER_REAL, 0)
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


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_an_interrupt_in_a_query_callback_is_raised_after_it(handlers, monkeypatch, signum):
    space, probe = overlapping_space()
    calls = interrupt_inside_the_callback(monkeypatch, signum)
    with pytest.raises(KeyboardInterrupt, match=f"signal {signum}"):
        hits = space.shape_query(probe)  # the callbacks all complete ...
        assert len(hits) == 5 and len(calls) == 5
        time.sleep(1.0)  # ... and the deferred interrupt lands here
        pytest.fail("the interrupt was lost")


@pytest.mark.filterwarnings("ignore::pytest.PytestUnraisableExceptionWarning")
def test_without_the_handlers_cffi_drops_the_interrupt(monkeypatch):
    # Why the handlers exist: Python's own Ctrl-C handler raises inside the callback,
    # where cffi prints the exception and drops it.
    saved = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        space, probe = overlapping_space()
        interrupt_inside_the_callback(monkeypatch, signal.SIGINT)
        space.shape_query(probe)
        time.sleep(0.01)
    finally:
        signal.signal(signal.SIGINT, saved)


def test_an_interrupt_outside_callbacks_is_raised_at_once(handlers):
    with pytest.raises(KeyboardInterrupt, match="signal 2"):
        signal.raise_signal(signal.SIGINT)
        pytest.fail("not raised at once")

"""A stop (Ctrl-C, SIGTERM) raised where Python drops exceptions, in a finalizer such as pymunk's
garbage-collection callbacks, is raised again at the next safe point instead of being lost."""

from __future__ import annotations

import os
import signal
import time

import pytest

from altl.core.stops import Stopped, catching_stops, raise_stopped, signalled
from altl.files.taskfile import load_task, resolve_task
from altl.world.table import Table


class _SignalsWhenFreed:
    """Sends ``signum`` to this process from its finalizer, and waits there until the handler has run."""

    def __init__(self, signum: int) -> None:
        self.signum = signum

    def __del__(self) -> None:
        os.kill(os.getpid(), self.signum)
        deadline = time.monotonic() + 2
        while time.monotonic() < deadline:  # the handler runs here, between two of these bytecodes
            pass


@pytest.fixture(scope="module")
def table() -> Table:
    task = load_task(resolve_task("sandwich"))
    return Table(task.domain, task.scenes["paper"])


OBJ = load_task(resolve_task("sandwich")).scenes["paper"][0]


@pytest.mark.parametrize(("signum", "stop"), [(signal.SIGINT, KeyboardInterrupt), (signal.SIGTERM, Stopped)])
def test_a_stop_a_finalizer_dropped_is_raised_at_the_next_placement(table, capsys, signum, stop):
    obj = OBJ
    went_on = False
    with pytest.raises(stop), catching_stops((signum,)):
        _SignalsWhenFreed(signum)  # freed at once: the stop is raised inside __del__, and dropped there
        went_on = True
        table.place(obj, (0.0, 30.0))  # a physics settle: a safe point
    assert went_on  # the finalizer did swallow it
    assert "Exception ignored" not in capsys.readouterr().err  # raised again, so not reported as ignored
    table.reset()
    table.place(OBJ, (0.0, 30.0))  # once caught, nothing is pending


def test_outside_a_stop_the_handlers_are_as_before():
    before = signal.getsignal(signal.SIGTERM)
    with catching_stops((signal.SIGTERM,)):
        assert signal.getsignal(signal.SIGTERM) is raise_stopped
    assert signal.getsignal(signal.SIGTERM) is before


class _StopsWhenFreed:
    """Raises the stop of SIGINT from its finalizer, as a handler run there would: Python drops it."""

    def __del__(self) -> None:
        raise_stopped(signal.SIGINT, None)


@pytest.mark.filterwarnings("ignore::pytest.PytestUnraisableExceptionWarning")  # dropped on purpose
def test_a_stop_dropped_before_the_block_is_raised_as_it_begins():
    _StopsWhenFreed()  # dropped here, as one landing in importlib's callbacks while altl starts
    with pytest.raises(KeyboardInterrupt), catching_stops((signal.SIGINT,)):
        raise AssertionError("the block must not run")
    with catching_stops((signal.SIGINT,)):  # caught: nothing is pending any more
        pass


def test_a_keyboard_interrupt_some_code_raised_itself_is_told_from_a_real_ctrl_c():
    with catching_stops((signal.SIGINT, signal.SIGTERM)):
        assert not signalled(KeyboardInterrupt())  # altl's handler records a real one: none is recorded
        assert not signalled(Stopped(signal.SIGTERM))
        assert not signalled(SystemExit(0))
        with pytest.raises(KeyboardInterrupt) as real:
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(5)  # the handler runs here
        assert signalled(real.value)
    before = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:  # Python's own handler records nothing: any KeyboardInterrupt may be Ctrl-C
        assert signalled(KeyboardInterrupt())
    finally:
        signal.signal(signal.SIGINT, before)

"""Ctrl-C, SIGTERM and SIGHUP as exceptions, so that a stop from outside runs the clean-up Ctrl-C runs,
and is never lost.

``teach`` and ``evaluate`` both catch them around their work (``catching_stops``): the session file
is finished, the finished runs are kept, and the exit status is the shell's 128 + the signal's number.

Python runs a signal's handler wherever the main thread is, a finalizer too: pymunk frees its bodies
in garbage-collection callbacks, and an exception raised there is printed as "Exception ignored" and
dropped, so the stop would be lost (and in ``teach``, whose handler ignores later signals, every later
one too). The handler therefore records the stop before raising it, and ``check_stopped``, called at
safe points (each physics settle, each iteration, each prompt), raises a recorded stop again.

That record also tells a stop from outside from a ``KeyboardInterrupt`` some code raised itself
(``signalled``): a plug-in's is its mistake, not a reason to stop.
"""

from __future__ import annotations

import signal
import sys
import threading
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from typing import Any

STOPPING = (signal.SIGTERM, signal.SIGHUP)  # the terminal closing sends SIGHUP
_PENDING: list[int] = []  # the signal being stopped for, from its handler until the stop is caught


class Stopped(BaseException):
    """SIGTERM or SIGHUP arrived (a ``BaseException``, as ``KeyboardInterrupt``: nothing catches it by accident)."""

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = signum

    @property
    def why(self) -> str:
        """``terminated (SIGTERM)`` or ``hung up (SIGHUP)``."""
        name = signal.Signals(self.signum).name
        return f"{'terminated' if self.signum == signal.SIGTERM else 'hung up'} ({name})"

    @property
    def exit_code(self) -> int:
        return 128 + self.signum


def stop_reason(error: BaseException) -> str | None:
    """What stopped the program, in words, when ``error`` is a stop: ``interrupted (Ctrl-C)`` (SIGINT),
    ``terminated (SIGTERM)``, ``hung up (SIGHUP)``, ``output closed (SIGPIPE)`` (the reader of its
    output stopped reading: it ends as a Unix tool ends on SIGPIPE); ``None`` for any other exception."""
    if isinstance(error, KeyboardInterrupt):
        return "interrupted (Ctrl-C)"
    if isinstance(error, SystemExit) and error.code == 128 + signal.SIGPIPE:
        return "output closed (SIGPIPE)"
    return error.why if isinstance(error, Stopped) else None


def _stop(signum: int) -> BaseException:
    return KeyboardInterrupt() if signum == signal.SIGINT else Stopped(signum)


def raise_stopped(signum: int, frame: object) -> None:
    """A signal handler: record the stop, and raise it (``KeyboardInterrupt`` for SIGINT, else ``Stopped``)."""
    _PENDING[:] = [signum]
    raise _stop(signum)


_RECORDING: set[Any] = {raise_stopped}  # the handlers that record their stop (through raise_stopped)


def signalled(error: BaseException) -> bool:
    """Whether ``error`` may be a stop from outside, and so must go on stopping the program: a
    ``KeyboardInterrupt`` or ``Stopped`` while a stop is recorded, or a ``KeyboardInterrupt`` in the
    main thread while SIGINT is handled by a handler that records nothing (Python's own, in a program
    that is not altl's command line). False: the code that raised it raised it itself."""
    if not isinstance(error, KeyboardInterrupt | Stopped):
        return False
    if _PENDING:
        return True
    if isinstance(error, Stopped) or threading.current_thread() is not threading.main_thread():
        return False  # only raise_stopped raises Stopped for a signal; Python delivers signals to the main thread
    handler = signal.getsignal(signal.SIGINT)
    return not (handler in (signal.SIG_IGN, signal.SIG_DFL) or any(handler is h for h in _RECORDING))


def check_stopped() -> None:
    """At a safe point: raise again a stop whose exception Python dropped (see the module's docstring)."""
    if _PENDING:
        raise _stop(_PENDING[0])


def _quiet(unraisable: Any) -> None:
    """``sys.unraisablehook`` while stops are caught: a dropped stop is raised again, so not reported."""
    if not (_PENDING and issubclass(unraisable.exc_type, KeyboardInterrupt | Stopped)):
        _HOOK[0](unraisable)


_HOOK = [sys.unraisablehook]


def _hush_dropped_stops() -> None:
    """Make ``_quiet`` the unraisable hook, in front of the one in place (once: it may be already)."""
    if sys.unraisablehook is not _quiet:
        _HOOK[0], sys.unraisablehook = sys.unraisablehook, _quiet


def catch_stops_from_start(signals: Iterable[int]) -> None:
    """For a program's whole life: ``signals`` raise their recorded stop, and a dropped one is not reported."""
    for s in signals:
        signal.signal(s, raise_stopped)
    _hush_dropped_stops()


@contextmanager
def catching_stops(signals: Iterable[int], handler: Any = raise_stopped) -> Iterator[None]:
    """Within the block, ``signals`` raise their stop through ``handler``, which records it with
    ``raise_stopped`` (main thread only: Python delivers signals there); a stop a finalizer dropped is
    not reported as an ignored exception, since ``check_stopped`` raises it again, and one dropped
    before the block (while the program was starting) is raised as it begins. Afterwards the previous
    handlers are back, and no stop is pending."""
    previous, hook = {}, sys.unraisablehook
    _RECORDING.add(handler)
    if threading.current_thread() is threading.main_thread():
        previous = {s: signal.signal(s, handler) for s in signals}
    _hush_dropped_stops()
    try:
        check_stopped()
        yield
    finally:
        _PENDING.clear()
        sys.unraisablehook = hook
        for s, old in previous.items():
            signal.signal(s, old)

"""SIGTERM and SIGHUP as an exception, so that a stop from outside runs the clean-up Ctrl-C runs.

``teach`` and ``evaluate`` both catch it around their work: the session file is finished, the
finished runs are kept, and the exit status is the shell's 128 + the signal's number.
"""

from __future__ import annotations

import signal

STOPPING = (signal.SIGTERM, signal.SIGHUP)  # the terminal closing sends SIGHUP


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


def raise_stopped(signum: int, frame: object) -> None:
    """A signal handler: raise ``Stopped`` in the main thread."""
    raise Stopped(signum)

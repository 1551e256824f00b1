"""``altl replay --step`` in a real terminal (a pseudo-terminal): Enter, q, Ctrl-D and Ctrl-C."""

from __future__ import annotations

import fcntl
import os
import pty
import select
import subprocess
import sys
import termios
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SESSION = ROOT / "sessions" / "paper-sandwich.mcap"
PROMPT = b"Enter for the next row, q to stop"


class Terminal:
    """``python -m altl ARGS`` with a pseudo-terminal as its controlling terminal, stdin, stdout and stderr."""

    def __init__(self, *args: str) -> None:
        self.master, slave = pty.openpty()

        def controlling() -> None:  # in the child, after setsid: keys like Ctrl-C signal it, as a terminal's do
            fcntl.ioctl(0, termios.TIOCSCTTY, 0)

        self.process = subprocess.Popen([sys.executable, "-m", "altl", *args], cwd=ROOT, stdin=slave, stdout=slave,
                                        stderr=slave, start_new_session=True, preexec_fn=controlling,
                                        env={**os.environ, "COLUMNS": "80", "LINES": "24"})
        os.close(slave)
        self.output = b""

    def read_until(self, wanted: bytes, timeout: float = 60) -> None:
        end = time.monotonic() + timeout
        while wanted not in self.output:
            assert time.monotonic() < end, self.output.decode(errors="replace")
            if select.select([self.master], [], [], 0.5)[0]:
                self.output += os.read(self.master, 65536)

    def press(self, keys: bytes) -> None:
        os.write(self.master, keys)

    def finish(self, timeout: float = 60) -> int:
        """Read to the end; the exit status."""
        end = time.monotonic() + timeout
        while True:
            assert time.monotonic() < end, self.output.decode(errors="replace")
            if select.select([self.master], [], [], 0.5)[0]:
                try:
                    chunk = os.read(self.master, 65536)
                except OSError:  # the other end closed: everything is read
                    break
                if not chunk:
                    break
                self.output += chunk
            elif self.process.poll() is not None:
                break
        os.close(self.master)
        return self.process.wait(timeout)

    @property
    def text(self) -> str:
        return self.output.decode(errors="replace")


@pytest.fixture
def stepping():
    terminal = Terminal("replay", str(SESSION), "--step")
    yield terminal
    if terminal.process.poll() is None:
        terminal.process.kill()
        terminal.process.wait()


@pytest.mark.parametrize("key", [b"q\r", b"\x04"], ids=["q", "ctrl-d"])
def test_q_or_ctrl_d_ends_the_walk_and_the_replay_still_checks_the_file(stepping, key):
    stepping.read_until(PROMPT)
    stepping.press(b"\r")  # the next row
    stepping.read_until(b"AL 1")
    stepping.read_until(PROMPT)
    stepping.press(key)
    assert stepping.finish() == 0, stepping.text  # 1 is replay's code for a session that differs
    assert "Aborted" not in stepping.text
    assert "replay matches the record (60 messages compared)" in stepping.text


def test_ctrl_c_ends_the_line_before_altl_ends(stepping):
    stepping.read_until(PROMPT)
    stepping.press(b"\x03")
    assert stepping.finish() == 130
    after = stepping.text.rsplit(PROMPT.decode(), 1)[1]
    assert after.endswith("\n"), repr(after)  # the shell's prompt starts a line of its own
    assert "Traceback" not in stepping.text


def test_a_ctrl_c_a_finalizer_dropped_ends_the_walk_before_its_next_prompt_waits(monkeypatch):
    # Python runs a handler inside a finalizer too (pymunk frees bodies in garbage-collection
    # callbacks), where its KeyboardInterrupt is dropped: the prompt then waited on for ever
    import io
    import signal

    from rich.console import Console

    from altl.cli.commands.replay import _next_row
    from altl.core import stops

    monkeypatch.setattr(stops, "_PENDING", [signal.SIGINT])  # as the handler records a stop it raises
    monkeypatch.setattr("sys.stdin", io.StringIO("\n"))  # Enter, were it read
    with pytest.raises(KeyboardInterrupt):
        _next_row(Console(file=io.StringIO()))


def test_a_ctrl_c_dropped_while_the_prompt_is_printed_ends_the_wait(monkeypatch):
    # The race the check before the prompt leaves: the handler runs in a finalizer while the prompt
    # itself is printed, after that check and before the read blocks
    import io
    import signal
    import threading

    from rich.console import Console

    from altl.cli.commands.replay import _next_row
    from altl.core import stops

    class Printing(Console):
        def print(self, *args, **kwargs):
            super().print(*args, **kwargs)
            stops._PENDING[:] = [signal.SIGINT]  # as the dropped handler leaves it

    master, slave = pty.openpty()  # a terminal: what the person types
    monkeypatch.setattr(stops, "_PENDING", [])
    monkeypatch.setattr("sys.stdin", os.fdopen(slave))
    late = threading.Timer(3, os.write, (master, b"\n"))  # Enter, long after: the walk must not wait for it
    late.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            _next_row(Printing(file=io.StringIO()))
    finally:
        late.cancel()
        sys.stdin.close()
        os.close(master)


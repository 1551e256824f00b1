"""``altl replay --step`` in a real terminal (a pseudo-terminal): Enter, q, Ctrl-D and Ctrl-C."""

from __future__ import annotations

import fcntl
import os
import pty
import re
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

    def __init__(self, *args: str, lines: int = 24) -> None:
        self.master, slave = pty.openpty()

        def controlling() -> None:  # in the child, after setsid: keys like Ctrl-C signal it, as a terminal's do
            fcntl.ioctl(0, termios.TIOCSCTTY, 0)

        self.process = subprocess.Popen([sys.executable, "-m", "altl", *args], cwd=ROOT, stdin=slave, stdout=slave,
                                        stderr=slave, start_new_session=True, preexec_fn=controlling,
                                        env={**os.environ, "COLUMNS": "80", "LINES": str(lines)})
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


def _frames(text: str) -> list[list[str]]:
    """The screens a walk drew, each as its lines without styles (a screen starts where it is cleared)."""
    plain = re.sub(r"\x1b\[[0-9;?]*[A-Za-z]", "", text.replace("\x1b[2J", "\f"))
    return [frame.splitlines() for frame in plain.split("\f")[1:]]


def _walk_to_the_end(terminal: Terminal) -> list[list[str]]:
    """Enter at every prompt to the walk's end; the screens it drew."""
    prompts, end = 0, time.monotonic() + 120
    while True:
        while terminal.output.count(PROMPT) == prompts and b"replay matches" not in terminal.output:
            assert time.monotonic() < end, terminal.text
            if select.select([terminal.master], [], [], 0.5)[0]:
                terminal.output += os.read(terminal.master, 65536)
        if b"replay matches" in terminal.output:
            break
        prompts += 1
        terminal.press(b"\r")
    assert terminal.finish() == 0, terminal.text
    return _frames(terminal.text)


def test_every_row_is_shown_under_the_same_header_at_the_same_width_within_the_screen(stepping):
    frames = _walk_to_the_end(stepping)
    steps, end = frames[:-1], frames[-1]
    assert len(steps) == 8  # the demonstration asked for, AL 1 to AL 7; AL 8 is shown in the whole table at the end
    header = next(line for line in end if "Iter" in line)
    for k, frame in enumerate(steps):
        assert len(frame) <= 24, "\n".join(frame)  # the prompt's line included: nothing scrolls off
        assert header in frame, "\n".join(frame)  # the columns keep their widths as rows are added
        newest = "Demo 2*" if k == 0 else f"AL {k}"
        assert any(line.startswith(f"│ {newest} ") for line in frame), "\n".join(frame)
    assert "… " in steps[-1][0] and "rows above" in steps[-1][0]  # the earliest rows left the window
    assert all(any(line.startswith(f"│ {name} ") for line in end) for name in ("Demo 1", "AL 1", "AL 8"))


def test_a_note_is_shown_with_the_row_of_its_iteration(tmp_path):
    from typer.testing import CliRunner

    from altl.cli.app import app

    session = tmp_path / "s.mcap"  # the first answer given, taken back (u), given again; then quit
    taught = CliRunner().invoke(app, ["teach", "--out", str(session)], input="\n" * 8 + "y\nu\nn\ny\ny\nq\n")
    assert taught.exit_code == 0, taught.output
    terminal = Terminal("replay", str(session), "--step", lines=60)
    try:
        frames = _walk_to_the_end(terminal)
    finally:
        if terminal.process.poll() is None:
            terminal.process.kill()
    note = "AL 1: the teacher took back"
    shown = [k for k, frame in enumerate(frames) if any(note in line for line in frame)]
    first_al1 = next(k for k, frame in enumerate(frames) if any(line.startswith("│ AL 1 ") for line in frame))
    assert shown and shown[0] == first_al1 and shown[-1] == len(frames) - 1, shown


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

    from altl.cli.stepping import _next_row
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

    from altl.cli.stepping import _next_row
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


"""A prompt's line: what was typed before the prompt is left out at a terminal (never from a script),
and a stop recorded while the prompt waits ends the wait. On a real pseudo-terminal."""

from __future__ import annotations

import os
import pty
import select
import signal

import pytest

from altl.cli.typed import MAX_LINE, TooLong, discard_typed_ahead, typed_line, wait_for_input
from altl.core import stops


@pytest.fixture
def terminal():
    """``(keyboard, stdin)``: bytes written to the first are typed at the terminal the second reads."""
    keyboard, slave = pty.openpty()
    with os.fdopen(slave) as stdin:
        yield keyboard, stdin
    os.close(keyboard)


def test_lines_typed_ahead_at_a_terminal_are_left_out(terminal):
    keyboard, stdin = terminal
    os.write(keyboard, b"y\nn\n")  # two answers in one burst
    assert stdin.readline() == "y\n"  # the question on screen takes the first
    assert discard_typed_ahead(stdin)  # the next question is shown: the "n" was not typed for it
    os.write(keyboard, b"q\n")
    assert stdin.readline() == "q\n"
    assert not discard_typed_ahead(stdin)  # nothing waiting


def test_a_script_piped_in_keeps_every_line():
    read, write = os.pipe()
    os.write(write, b"y\nn\n")
    os.close(write)
    with os.fdopen(read) as script:
        assert script.readline() == "y\n"
        assert not discard_typed_ahead(script)
        assert script.readline() == "n\n"


@pytest.mark.parametrize("typed", [b"\n", b"\x04"], ids=["a line", "ctrl-d"])
def test_the_wait_for_input_ends_when_the_terminal_has_something_to_read(terminal, typed):
    keyboard, stdin = terminal
    os.write(keyboard, typed)  # the end of input (Ctrl-D) is something to read too
    wait_for_input(stdin)
    assert stdin.readline() == ("\n" if typed == b"\n" else "")


def test_the_wait_for_input_raises_a_recorded_stop_while_the_terminal_has_nothing(terminal, monkeypatch):
    monkeypatch.setattr(stops, "_PENDING", [signal.SIGINT])  # as a handler a finalizer ran leaves it
    with pytest.raises(KeyboardInterrupt):
        wait_for_input(terminal[1])


def test_a_line_longer_than_a_person_types_is_read_past_and_never_held(tmp_path, monkeypatch):
    script = tmp_path / "script.txt"
    script.write_text("x" * (5 * MAX_LINE) + "\ny\n" + "z" * (3 << 20))  # a paste gone wrong; a line without end
    with script.open() as stdin:
        monkeypatch.setattr("sys.stdin", stdin)
        with pytest.raises(TooLong, match="a line of more than 10,000 characters; type it again"):
            typed_line()
        assert typed_line() == "y"  # the line after it
        with pytest.raises(EOFError):  # no end of line in a mebibyte: the input ends there
            typed_line()
        assert stdin.tell() < (2 << 20) + 6 * MAX_LINE  # read past a part at a time, not to the end


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGHUP], ids=["SIGTERM", "SIGHUP"])
def test_a_stop_at_a_prompt_is_told_on_a_line_of_its_own(tmp_path, sig):
    # it was printed after the open prompt: "3/4 meat [large red circle (new)]: terminated …"
    import re
    import subprocess
    import sys
    import time

    keyboard, child = pty.openpty()
    process = subprocess.Popen([sys.executable, "-m", "altl", "teach", "--out", str(tmp_path / "s.mcap")],
                               stdin=child, stdout=child, stderr=child, env={**os.environ, "COLUMNS": "100"})
    os.close(child)
    screen, end = b"", time.monotonic() + 60
    try:
        while time.monotonic() < end:
            if b"1/4 bread" in screen and screen.rstrip().endswith(b":"):  # the prompt is up
                process.send_signal(sig)
                break
            if select.select([keyboard], [], [], 0.2)[0]:
                screen += os.read(keyboard, 65536)
        while process.poll() is None or select.select([keyboard], [], [], 0.2)[0]:
            try:
                screen += os.read(keyboard, 65536)
            except OSError:
                break
    finally:
        process.kill()
        os.close(keyboard)
    lines = re.sub(r"\x1b\[[0-9;?]*[A-Za-z]", "", screen.decode(errors="replace")).splitlines()
    told = [line for line in lines if "the session so far is saved" in line]
    assert told and told[0].startswith(("terminated (SIGTERM)", "hung up (SIGHUP)")), lines[-5:]

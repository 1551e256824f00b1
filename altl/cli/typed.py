"""What a person types at a prompt: a line typed before the prompt was shown is not taken as its
answer, and a stop never leaves the prompt waiting.

A terminal gives a read one line at a time, so what was typed ahead (a second ``y`` while the robot
worked, a paste of several lines) still waits in the terminal when the next prompt is printed. In a
study every recorded answer must reply to a question the person saw, timed from when they saw it: so
that input is dropped, and the person told. Lines read from a pipe or a file (a script) are all
taken, in order.
"""

from __future__ import annotations

import select
import sys
from collections.abc import Callable
from typing import Any

from altl.core.stops import check_stopped

_KEYS = ("y = yes", "n = no", "? = explain", "u = undo the last answer", "q = quit (the session is saved)")
HELP = ", ".join(_KEYS)  # the keys of every question


def yes_no_help(undo: bool) -> str:
    """The keys of a yes/no question; a contradiction's has no ``u`` (its ``n`` is the way back)."""
    return ", ".join(key for key in _KEYS if undo or not key.startswith("u "))


# What ? adds to a question asked again (only a robot that assumes a teacher error asks one again)
ASKED_AGAIN = (" It asks a question again because it allows that an answer can be a slip (it assumes you err now "
               "and then): answer as you see it now; it weighs both answers.")


def yes_no_prompt(question: str, undo: bool = True) -> str:
    """``question`` (markup) with the keys it takes."""
    return f"{question} [dim]\\[y/n/?/{'u/' if undo else ''}q][/] "


MAX_LINE, _MAX_SKIPPED = 10_000, 1 << 20  # characters of one line; read past a longer one
TYPED_AHEAD = "  (what was typed before this prompt appeared is left out: answer here)"


def _terminal(stream: Any = None) -> int | None:
    """The file descriptor of ``stream`` (standard input) when it is a terminal, else ``None``."""
    stream = sys.stdin if stream is None else stream
    try:
        return int(stream.fileno()) if stream.isatty() else None
    except (AttributeError, OSError, ValueError):
        return None


def discard_typed_ahead(stream: Any = None) -> bool:
    """Drop what was typed at the terminal ``stream`` (standard input) before now; whether a whole
    line was waiting. Anything but a terminal is left as it is (False)."""
    try:
        import termios  # POSIX: elsewhere nothing is dropped
    except ImportError:
        return False
    fd = _terminal(stream)
    if fd is None:
        return False
    try:
        waiting = bool(select.select([fd], [], [], 0)[0])
        termios.tcflush(fd, termios.TCIFLUSH)
        return waiting
    except (OSError, ValueError, termios.error):
        return False


def wait_for_input(stream: Any = None) -> None:
    """Wait until the terminal ``stream`` (standard input) has a line or its end to read, raising a
    recorded stop meanwhile. A stop dropped between the last safe point and a blocking read (a prompt
    being printed can run a finalizer) would otherwise leave the read waiting for ever. Anything but
    a terminal returns at once: a pipe's lines may already wait in Python's buffer, where select does
    not see them, while a terminal gives a read one line at a time."""
    fd = _terminal(stream)
    while fd is not None:
        check_stopped()
        try:
            if select.select([fd], [], [], 0.1)[0]:
                return
        except (OSError, ValueError):  # not a descriptor select takes: the read itself will tell
            return


def typed_line(read: Callable[[], str] | None = None) -> str:
    """The next line ``read`` gives, or (``None``) standard input's, once it is there or a stop is:
    ``EOFError`` at its end. A line is what was typed, whole (Ctrl-D after some text hands that text
    on, as ``cat`` takes it; ``input()`` dropped its last character), and at most ``MAX_LINE``
    characters: a longer one (a paste gone wrong, a binary file) is read past, never held, and
    ``TooLong``."""
    if read is not None:
        return read()
    wait_for_input()
    line = sys.stdin.readline(MAX_LINE + 1)
    if not line:
        raise EOFError
    if len(line) > MAX_LINE and not line.endswith("\n"):
        for _ in range(_MAX_SKIPPED // MAX_LINE):  # the rest of it, a part at a time
            rest = sys.stdin.readline(MAX_LINE)
            if not rest:
                raise EOFError
            if rest.endswith("\n"):
                raise TooLong(f"a line of more than {MAX_LINE:,} characters; type it again")
        raise EOFError  # no end of line in a mebibyte: no person typed this
    if not line.endswith("\n") and _terminal() is not None:  # ended by Ctrl-D: what follows starts a line of its own
        sys.stdout.write("\n")
        sys.stdout.flush()
    return line.removesuffix("\n")


class TooLong(Exception):  # noqa: N818 - what the person is told, as a message
    """A line longer than a person types."""

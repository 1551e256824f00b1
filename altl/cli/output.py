"""Where the command line writes: results on stdout, messages on stderr, errors as one line.

Every string that comes from a user (a label, a path, a recorded value) is printed as text, never
read as rich markup: ``[/]`` in a task label must neither crash nor vanish.
"""

from __future__ import annotations

import contextlib
import os
import sys
import traceback
from collections.abc import Sequence
from typing import Any, NoReturn

import typer
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from altl.core.text import CONTROL, escaped
from altl.errors import AltlError, InputError, PluginError

BROKEN_PIPE = 128 + 13  # the shell's code for a process ended by SIGPIPE
DEBUG_ENV = "ALTL_DEBUG"  # set by ``altl --debug``


class _Console(Console):
    def on_broken_pipe(self) -> None:
        """A reader that stopped reading (``| head``): end quietly, as a Unix tool ends (rich's own
        way exits 1, the code of a failed run)."""
        self.quiet = True
        silence_stdout()
        raise SystemExit(BROKEN_PIPE)


def silence_stdout() -> None:
    """Standard output pointed at /dev/null: what is still buffered for it (a reader gone, a full disk)
    is dropped there, so that no later write, nor Python's last flush, fails again."""
    with contextlib.suppress(OSError):
        os.dup2(os.open(os.devnull, os.O_WRONLY), 1)


def out() -> Console:
    """The console for results (stdout); made when needed, so that test runners capture it."""
    return _Console(emoji=False)  # ":x:" in a name or a file name is those three characters


def err() -> Console:
    """The console for progress and messages (stderr)."""
    return _Console(stderr=True, emoji=False)


def say(console: Console, style: str, text: str) -> None:
    """Print ``text`` (taken literally) in ``style`` (rich markup, ours) as one line, left whole: a path
    in it is never broken by a line break (the terminal wraps it where it must). Prose: ``tell``."""
    console.print(f"[{style}]{escape(text)}[/]" if style else escape(text), highlight=False, soft_wrap=True)


def tell(console: Console, style: str, text: str) -> None:
    """Print the sentences ``text`` (taken literally) in ``style``, wrapped between words at the
    console's width, as the robot's questions and explanations are."""
    console.print(f"[{style}]{escape(text)}[/]" if style else escape(text), highlight=False)


def counted(n: int, noun: str) -> str:
    """``1 message``, ``2 messages``."""
    return f"{n} {noun}{'' if n == 1 else 's'}"


def percent(p: float) -> str:
    """``p`` as a percentage, with a decimal when whole percents would hide it (96.5 %, not 96 % or
    97 %); short of certainty it never reads 100 % (99.96 % is "> 99.9%")."""
    if p < 1 and round(p * 100, 1) >= 100:
        return "> 99.9%"
    return f"{p:.0%}" if round(p * 100, 1) == round(p * 100) else f"{p:.1%}"


def point(xz: Sequence[float], digits: int, sep: str = ", ") -> str:
    """``x, z`` in cm to ``digits`` decimals; what rounds to zero is ``0``, never ``-0``."""
    return sep.join(f"{round(float(v), digits) + 0.0:.{digits}f}" for v in xz)


# The library names a bad value by the parameter that took it (``noise``, ``strategies``); a command
# names it by the option or argument the user typed.
_GIVEN_AS = {"task": "TASK", "noises": "--noise", "strategies": "--strategy", "recoveries": "--recovery",
             "teacher_errors": "--teacher-error", **{name: f"--{name}" for name in (
                 "scene", "demos", "noise", "recovery", "strategy", "teacher", "seed", "trials", "workers",
                 "record", "plot")}}


def error_line(error: AltlError | str) -> str:
    """The one line an error is printed as (markup already escaped, and every control character: a
    path with a newline in it stays on the line); a value is named as the command line gives it."""
    if isinstance(error, InputError) and error.field in _GIVEN_AS:
        error = InputError(error.message, where=error.where, field=_GIVEN_AS[error.field])
    return f"[bold red]altl: error:[/] {escape(CONTROL.sub(escaped, str(error)))}"


def debugging() -> bool:
    """Whether ``altl --debug`` asked for tracebacks."""
    return bool(os.environ.get(DEBUG_ENV)) or "--debug" in sys.argv


def fail(error: AltlError, then: str = "") -> NoReturn:
    """Print one clear line for ``error`` (and ``then``, what became of the work: ``the session so far
    is saved in …``) on stderr and exit with its code. An exception a plug-in raised (a
    ``PluginError``'s cause) is the plug-in author's to debug: ``--debug`` prints its traceback first,
    and without it the line says so."""
    line = error_line(error) + (escape(f"; {then}") if then else "")
    plugin = error if isinstance(error, PluginError) else error.__cause__  # a batch stopped by a plug-in's error
    if isinstance(plugin, PluginError) and plugin.raised:
        if debugging():
            traceback.print_exception(plugin, file=sys.stderr)
        else:
            line += escape("; run again with --debug after 'altl' for the plug-in's traceback")
    err().print(line, highlight=False, soft_wrap=True)
    raise typer.Exit(code=error.exit_code)


class LiteralTable(Table):
    """A rich table whose text (title, caption, cells) is shown as written, never read as markup: a
    task named ``[red]odd[/]`` or a label ``[/]base`` is printed as such, not styled or a crash. Its
    title and caption start at the left, and are not padded with spaces to the table's width (as
    rich's ``left`` pads them, so that every line of a file or a copy ended in tens of spaces)."""

    def __init__(self, *headers: Any, title: Any = None, **kw: Any) -> None:
        kw = {"title_justify": "default", "caption_justify": "default", **kw}
        super().__init__(*headers, title=escape(title) if isinstance(title, str) else title, **kw)

    def add_row(self, *cells: Any, **kw: Any) -> None:
        super().add_row(*(escape(c) if isinstance(c, str) else c for c in cells), **kw)

    def set_caption(self, text: str, **kw: Any) -> None:
        """The caption ``text`` (and ``caption_justify``, ``caption_style`` …), taken literally."""
        self.caption = escape(text)
        for name, value in kw.items():
            setattr(self, f"caption_{name}", value)

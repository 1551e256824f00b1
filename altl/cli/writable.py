"""Output paths checked before any work starts: a result is never computed only to be lost.

Missing folders are created (as ``teach --out`` does); a target that cannot be written is an
``InputError`` naming the option, found by really creating a file there (permission bits alone say
nothing for root or a read-only mount). ``-`` means standard output, where an option allows it.
"""

from __future__ import annotations

import contextlib
import errno
import os
import stat
import sys
import tempfile
from collections.abc import Callable, Collection, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

from altl.errors import InputError

STDOUT = "-"  # as a file name: standard output
_STDOUT_NAMES = (STDOUT, "/dev/stdout", "/dev/fd/1", "/proc/self/fd/1")  # what names it: written as '-' is


def is_stdout(path: Path | str | None) -> bool:
    """Whether ``path`` names standard output: ``-``, or ``/dev/stdout`` and its aliases (opened as a
    file it would be emptied, or replaced, under the shell's ``>>``)."""
    return path is not None and str(path) in _STDOUT_NAMES


def identity(path: Path | str) -> object:
    """What ``path`` names, however written: the file itself (a link, a hard link or another path to it
    is the same file), or for a file that is not there, the path a write would create (every link on
    the way followed, a dangling one too)."""
    try:
        found = os.stat(path)
    except (OSError, ValueError):
        return Path(os.path.realpath(path))
    return (found.st_dev, found.st_ino)


def check_outputs(outputs: dict[str, Path | str | None], pipes: Collection[str] = (),
                  inputs: Collection[Path | str] = (), made: Made | None = None) -> bool:
    """That the files ``outputs`` name (option → its file; ``None``: not asked for) can be written as
    asked: at most one of the options ``pipes`` is ``-`` (more would mix on stdout), no two name one
    file (the second would overwrite the first without a word), none is one of the command's
    ``inputs`` (a task file, its domain file, a session file read), and none is one of the new files
    that ``made`` plans (``--record``'s sessions), written before the outputs. Files are compared as
    what they are, through links too (``identity``). Whether one writes to stdout; else an
    ``InputError`` naming the option."""
    piped = [what for what in pipes if is_stdout(outputs.get(what))]
    if len(piped) > 1:
        raise InputError(f"only one output can be '-' (stdout), not {' and '.join(piped)}", field=piped[1])
    read = {identity(given) for given in inputs}
    seen: dict[object, str] = {}
    stdout = _stdout_file()
    for what, path in outputs.items():
        if path is None or what in piped or is_stdout(path):  # stdout where an option does not take it: its own
            continue
        key, option = identity(path), what.split("'")[0]
        if str(path).startswith(("/dev/fd/", "/proc/self/fd/", "/dev/stderr")):
            raise InputError(f"{str(path)!r} is a descriptor of altl's own; give '-' for standard output, or a file",
                             field=option)
        if key == stdout:
            raise InputError(f"{str(path)!r} is where standard output goes (the shell's > or >>), and writing it "
                             "would lose what goes there; give '-' to write it to standard output, or another file",
                             field=option)
        if key in seen:
            raise InputError(f"{seen[key]} and {what} would both write {str(path)!r}; give each its own file",
                             field=option)
        seen[key] = what
        if key in read:
            raise InputError(f"{str(path)!r} is one of the files this command reads; give the output its own "
                             "file", field=option)
        if made is not None and made.plans(path):
            raise InputError(f"{str(path)!r} is one of the session files {made.option} writes, and the output "
                             "would replace it; give the output its own file", field=option)
    return bool(piped)


def _stdout_file() -> object:
    """The regular file standard output is redirected to, as ``identity`` gives it; ``None`` for any
    other (a terminal, a pipe)."""
    try:
        found = os.fstat(1)
    except OSError:
        return None
    return (found.st_dev, found.st_ino) if stat.S_ISREG(found.st_mode) else None


@dataclass(frozen=True)
class Made:
    """The new files an option (``--record``) writes into ``folder``, all named by ``plan()``, which is
    called only for an output in that folder (a batch of 100,000 trials plans as many names)."""

    option: str
    folder: Path
    plan: Callable[[], Iterable[Path]]

    def plans(self, path: Path | str) -> bool:
        """Whether writing ``path`` would write one of the planned files (they do not exist yet)."""
        real = Path(os.path.realpath(path))
        if real.parent != Path(os.path.realpath(self.folder)):
            return False
        return any(planned.name == real.name for planned in self.plan())


def not_stdout(path: Path | str | None, what: str, why: str, noun: str = "file") -> None:
    """An ``InputError`` naming the option ``what`` when ``path`` is ``-``: a session file (or a
    folder of them) is no stream; ``why`` says what stdout cannot be for it."""
    if is_stdout(path):
        raise InputError(f"{why}; give a {noun} name (./- for a {noun} named '-')", field=what)


def shown_target(path: Path | str) -> str:
    """``path`` as a message names it: ``stdout`` for ``-``."""
    return "stdout" if is_stdout(path) else str(path)


def table_target(path: Path | None, what: str) -> Path | IO[str] | None:
    """Where a table option (``--csv``, ``--queries-csv``) writes: ``path`` checked, or stdout for ``-``."""
    if path is None or not is_stdout(path):
        return path if path is None else writable_file(path, what)
    return sys.stdout


def _probe(folder: Path, what: str) -> None:
    try:
        folder.mkdir(parents=True, exist_ok=True)
        fd, name = tempfile.mkstemp(dir=folder, prefix=".altl-probe-")
        os.close(fd)
        os.unlink(name)
    except FileExistsError:
        raise InputError(f"cannot write into {str(folder)!r}: it is a file, not a folder", field=what) from None
    except OSError as e:
        reason = e.strerror or type(e).__name__
        if not folder.is_absolute() and not cwd_exists():
            reason = "the current folder no longer exists (it was deleted or moved)"
        raise InputError(f"cannot write into {str(folder)!r}: {reason}", field=what) from None


def cwd_exists() -> bool:
    """Whether the current folder still exists ("." itself still stats: a deleted folder lives on while
    it is a process's current one)."""
    try:
        os.getcwd()
    except OSError:
        return False
    return True


def writable_file(path: Path, what: str) -> Path:
    """``path`` as a file that can be written (its folder created); ``what`` names the option."""
    from altl.files.replacing import is_session_file  # (mcap's import: only when an output is checked)

    path = Path(path)
    if _loop(path):
        raise InputError(f"{str(path)!r} is a loop of symbolic links; give a file name", field=what)
    if path.is_dir():
        raise InputError(f"{str(path)!r} is a folder; give a file name", field=what)
    _probe(path.parent if str(path.parent) else Path("."), what)
    if path.exists() and not os.access(path, os.W_OK):
        raise InputError(f"cannot write {str(path)!r}: permission denied", field=what)
    if is_session_file(path):
        raise InputError(f"{str(path)!r} is a session file, and altl never overwrites one; give another name",
                         field=what)
    return path


def _loop(path: Path) -> bool:
    """Whether ``path`` is a symbolic link that leads back to itself (nothing can be written there)."""
    try:
        os.stat(path)
    except OSError as e:
        return e.errno == errno.ELOOP
    except ValueError:
        return False
    return False


def writable_plot(plot: Path) -> None:
    """``--plot``'s figure and the data beside it can be written, in a format matplotlib writes (found
    before any work, not after it)."""
    from altl.evaluation.figure_files import check_own_data, check_plot_file, csv_path

    not_stdout(plot, "--plot", "a figure cannot go to stdout ('-'): it is a picture file, such as fig.png")
    writable_file(plot, "--plot")
    with contextlib.suppress(OSError):  # a figure is written whole and in one piece: to a file
        if not stat.S_ISREG(os.stat(plot).st_mode):
            raise InputError(f"{str(plot)!r} is not a regular file (a FIFO, a device); a figure is written to a "
                             "file", field="--plot")
    check_own_data(csv_path(plot), "--plot")
    check_plot_file(plot)


def write_plot(runs: Sequence[dict[str, Any]], plot: Path) -> None:
    """Plot ``runs`` to ``plot`` (checked by ``writable_plot``) and say what was written."""
    from altl.cli.output import err, say
    from altl.evaluation.plots import plot_runs

    plotted = plot_runs(runs, plot)
    say(err(), "", f"wrote {plot} and the data behind it, {plotted.data}")
    if plotted.missing:
        say(err(), "yellow", f"note: the plot's font has no glyph for {plotted.missing}; those characters of the "
            "names are drawn as boxes")


def writable_folder(path: Path, what: str) -> Path:
    """``path`` as a folder that files can be written into (created when missing)."""
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise InputError(f"{str(path)!r} is a file; give a folder", field=what)
    _probe(path, what)
    return path

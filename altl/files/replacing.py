"""An output file written whole or not at all: a table, a figure, a batch's JSON.

The file is written under a temporary name beside it and renamed over it once complete, so a write
that fails (a full disk, a file-size limit, a stop) leaves the earlier file as it was, or no file,
never a cut-off one; the failure names the file. What is not a regular file (a FIFO, a device,
``/dev/stdout``) is written in place, as it has no earlier content to keep.
"""

from __future__ import annotations

import contextlib
import errno
import os
import secrets
import stat
from collections.abc import Iterator
from pathlib import Path

from altl.errors import OutputError
from altl.files.salvage import MAGIC


@contextlib.contextmanager
def replacing(path: str | Path) -> Iterator[Path]:
    """The path to write ``path``'s new content to; ``OutputError`` naming ``path`` if it cannot be
    written. A link is followed: the file it points to is replaced, the link kept."""
    target = Path(os.path.realpath(path))
    try:
        mode = os.stat(target).st_mode
    except OSError as e:
        if e.errno == errno.ELOOP:  # a loop of links is no place to write, nor one to put a file in
            raise OutputError(f"{path}: cannot write: a loop of symbolic links") from None
        mode = None  # a new file (or one the write will say why it cannot make)
    if mode is not None and is_session_file(target):
        raise OutputError(f"{path}: is a session file, and altl never overwrites one; give another name")
    if mode is not None and not stat.S_ISREG(mode) or str(path).startswith(("/dev/", "/proc/")):
        # a FIFO, a device, a descriptor (/dev/stderr: renamed over, the file it points to would be lost)
        with _named(path):
            yield Path(path)
        return
    part = target.with_name(f".{target.stem}.{secrets.token_hex(4)}.part{target.suffix}")  # a suffix says the format
    try:
        try:  # made with the mode a new file gets (the umask applies); an existing file's is kept
            os.close(os.open(part, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
            if mode is not None:
                os.chmod(part, stat.S_IMODE(mode))
        except OSError:  # no room for a second file beside it (a folder one may write files in, not make them)
            with _named(path):
                yield Path(path)
            return
        with _named(path):
            yield part
            os.replace(part, target)
    except BaseException as e:
        if not isinstance(e, Exception):  # a stop (Ctrl-C, SIGTERM): the program says what it left unwritten
            e.unwritten = getattr(e, "unwritten", None) or str(path)  # type: ignore[attr-defined]
        raise
    finally:
        with contextlib.suppress(OSError):
            os.unlink(part)  # gone when renamed; else what was written of the new content


def is_session_file(path: str | Path) -> bool:
    """Whether ``path`` is a regular file that starts as an MCAP session file does (a FIFO is not
    opened: reading it would wait for a writer)."""
    try:
        if not stat.S_ISREG(os.stat(path).st_mode):
            return False
        with open(path, "rb") as f:
            return f.read(len(MAGIC)) == MAGIC
    except (OSError, ValueError):
        return False


@contextlib.contextmanager
def _named(path: str | Path) -> Iterator[None]:
    """An ``OSError`` inside as an ``OutputError`` naming ``path`` (a failed write names no file)."""
    try:
        yield
    except OSError as e:
        raise OutputError(f"{path}: cannot write: {e.strerror or e}") from None

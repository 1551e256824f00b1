"""Standard output and error as the program writes them: every character printable, every write whole.

A character the stream's encoding lacks is printed as ``?`` (a legacy locale, ``PYTHONIOENCODING=ascii``:
rich then draws its tables with ASCII lines), and in UTF-8 a byte of a file name that is not UTF-8 as
its escape (``\\udcff``), where Python ended altl with ``UnicodeEncodeError``. And standard output
is written whole or fails: Python's buffered writer takes a short write (what a file-size limit or a
full disk allows, with the error kept for the next write) as the whole, so a batch's JSON or table
on stdout was cut off without a word, exit 0; here the rest is written again, so the system's
refusal is raised and said, naming standard output.
"""

from __future__ import annotations

import io
import os
import sys
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from _typeshed import ReadableBuffer


class _Whole(io.RawIOBase):
    """File descriptor ``fd``, each write repeated until all of it is written or the system refuses."""

    def __init__(self, fd: int) -> None:
        super().__init__()
        self.fd = fd

    def writable(self) -> bool:
        return True

    def fileno(self) -> int:
        return self.fd

    def isatty(self) -> bool:
        return os.isatty(self.fd)

    def write(self, data: ReadableBuffer) -> int:
        view, done = memoryview(data).cast("B"), 0
        while done < len(view):
            try:
                done += os.write(self.fd, view[done:])
            except OSError as e:
                e.filename = e.filename or "standard output"
                raise
        return done

    def close(self) -> None:  # the descriptor is the process's, not this object's
        self.fd = -1
        super().close()


def prepared() -> None:
    """Standard output and error made so, when they are the process's own (not a test's capture)."""
    stdout = sys.stdout
    if isinstance(stdout, io.TextIOWrapper) and _fd(stdout) == 1:
        stdout.flush()  # (sys.__stdout__ keeps it, open: it does not own the descriptor either)
        sys.stdout = io.TextIOWrapper(io.BufferedWriter(_Whole(1)), encoding=stdout.encoding, errors=stdout.errors,
                                      line_buffering=stdout.line_buffering, write_through=stdout.write_through)
    for stream in (sys.stdout, sys.stderr):
        encoding = getattr(stream, "encoding", None) or "utf-8"
        if hasattr(stream, "reconfigure"):
            stream.reconfigure(errors="backslashreplace" if encoding.lower().replace("-", "").startswith("utf")
                               else "replace")


def _fd(stream: io.TextIOWrapper) -> int | None:
    try:
        return stream.fileno()
    except (OSError, ValueError):
        return None

"""Reading a file whole, safely: a regular file only, up to a size limit.

A FIFO, a device, a socket or a folder is refused as it is opened, without waiting for a writer or
reading a byte; a file over the limit, by its size or by what it gives while being read, is refused
too. Task files and session files are both read so, each wording the refusal its own way.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path


class NotRegular(Exception):  # noqa: N818 - a refusal each reader words as its own error
    """The path is not a regular file: ``str()`` says what it is ("a FIFO", "a folder" …)."""


class TooLarge(Exception):  # noqa: N818
    """The file holds more than the limit."""


def kind(mode: int) -> str:
    """What a file of ``mode`` is, in words."""
    if stat.S_ISDIR(mode):
        return "a folder"
    if stat.S_ISFIFO(mode):
        return "a FIFO"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    return "a socket" if stat.S_ISSOCK(mode) else "not a regular file"


def read_regular(path: str | Path, limit: int) -> bytes:
    """The whole file at ``path``, a regular file of at most ``limit`` bytes.

    Raises:
        NotRegular, TooLarge: as their names say.
        OSError: it cannot be opened or read. ValueError: the name holds a NUL byte.
    """
    # O_NONBLOCK: opening a FIFO must not wait for a writer; the type is checked on what was opened
    fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            raise NotRegular(kind(info.st_mode))
        if info.st_size > limit:
            raise TooLarge
        with os.fdopen(os.dup(fd), "rb") as f:  # read(n) takes n bytes of memory first: ask for what the file has
            data = f.read(info.st_size + 1)
            while info.st_size < len(data) <= limit and (more := f.read(min(1 << 20, limit + 1 - len(data)))):
                data += more  # it grew since fstat
    finally:
        os.close(fd)
    if len(data) > limit:  # it grew while being read
        raise TooLarge
    return data

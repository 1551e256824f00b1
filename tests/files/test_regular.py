"""Reading a file whole, safely: what task files and session files are both read with."""

from __future__ import annotations

import os
import socket
from pathlib import Path

import pytest

from altl.files.regular import NotRegular, TooLarge, read_regular


def test_a_regular_file_is_read_whole_up_to_its_limit(tmp_path: Path):
    (tmp_path / "f").write_bytes(b"x" * 100)
    assert read_regular(tmp_path / "f", 100) == b"x" * 100
    with pytest.raises(TooLarge):
        read_regular(tmp_path / "f", 99)


def test_what_is_not_a_regular_file_is_named_and_not_read(tmp_path: Path):
    os.mkfifo(tmp_path / "fifo")  # opening it for reading would wait for a writer
    for path, what in ((tmp_path, "a folder"), (tmp_path / "fifo", "a FIFO"), (Path("/dev/zero"), "a device")):
        with pytest.raises(NotRegular, match=f"^{what}$"):
            read_regular(path, 10)


def test_a_socket_cannot_even_be_opened(tmp_path: Path):
    with socket.socket(socket.AF_UNIX) as s:
        s.bind(str(tmp_path / "sock"))
        with pytest.raises(OSError, match="No such device or address"):
            read_regular(tmp_path / "sock", 10)


def test_a_missing_file_is_the_os_error():
    with pytest.raises(FileNotFoundError):
        read_regular("/nonexistent/x", 10)


def test_a_small_file_takes_memory_for_its_size_not_for_the_limit(tmp_path: Path):
    # A 256 MiB limit (session files) must not cost 256 MiB to read a 70 KB file: a memory limit then failed it
    import tracemalloc

    (tmp_path / "f").write_bytes(b"x" * 70_000)
    tracemalloc.start()
    try:
        data = read_regular(tmp_path / "f", 256 << 20)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert data == b"x" * 70_000 and peak < 1 << 20, peak


def test_a_file_that_grows_while_read_is_read_to_its_limit(tmp_path: Path, monkeypatch):
    path = tmp_path / "f"
    path.write_bytes(b"x" * 10)
    real_fstat = os.fstat

    def stale(fd):  # the size as it was before a writer appended
        info = real_fstat(fd)
        path.open("ab").write(b"y" * 90)
        return info

    monkeypatch.setattr(os, "fstat", stale)
    assert read_regular(path, 200) == b"x" * 10 + b"y" * 90
    path.write_bytes(b"x" * 10)
    with pytest.raises(TooLarge):
        read_regular(path, 50)

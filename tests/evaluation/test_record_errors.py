"""``evaluate --record``: what goes wrong after the up-front check is still one line, for 1 and N workers."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def evaluate(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "altl", "evaluate", "coffee", "--trials", "3", *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=120, stdin=subprocess.DEVNULL)


@pytest.mark.parametrize("workers", ["1", "2"])
def test_a_session_file_that_appears_after_the_check_is_one_line(tmp_path, workers):
    record = tmp_path / "rec"
    record.mkdir()
    taken = record / "serve-coffee-paper-n0-s0-t0001.mcap"  # the second trial's name, made by someone else
    taken.write_bytes(b"not ours")
    result = evaluate("--record", str(record), "--workers", workers)
    assert result.returncode == 2
    assert result.stderr.strip().splitlines() == [
        f"altl: error: {taken}: already exists; altl never overwrites a session file"]
    assert taken.read_bytes() == b"not ours"


def test_a_record_folder_given_as_a_file_is_one_line(tmp_path):
    target = tmp_path / "file"
    target.write_text("x")
    result = evaluate("--record", str(target))
    assert result.returncode == 2
    assert len(result.stderr.strip().splitlines()) == 1 and "is a file; give a folder" in result.stderr

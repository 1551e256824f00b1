"""Bytes after a session file's MCAP footer: a second session appended (``cat a.mcap b.mcap``) or junk.

They used to be passed over without a word: replay exited 0 with no note, export said complete, and
recover said "the file is complete" and dropped the second session. Now the file is not complete and
every command names the bytes after the footer.
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from altl.cli.app import app
from altl.files.sessionfile import read_session

runner = CliRunner()
SESSIONS = Path(__file__).resolve().parents[2] / "sessions"
COFFEE, SANDWICH = SESSIONS / "paper-coffee.mcap", SESSIONS / "paper-sandwich.mcap"


@pytest.fixture(params=["another session", "junk"])
def joined(request, tmp_path) -> tuple[Path, bytes]:
    """The coffee session with something after its footer, and what follows it."""
    after = SANDWICH.read_bytes() if request.param == "another session" else b"junk\n"
    path = tmp_path / "cat.mcap"
    path.write_bytes(COFFEE.read_bytes() + after)
    return path, after


def test_the_file_is_not_complete_and_its_note_names_the_bytes_after_the_footer(joined):
    path, after = joined
    record = read_session(path)
    assert not record.complete
    start = len(COFFEE.read_bytes())
    assert f"{len(after):,} byte" in record.end_note and f"footer (from byte {start} to the end)" in record.end_note
    assert record.by_topic("/altl/session")[0]["task"]["name"] == "serve-coffee"  # the first session is read
    appended = "another file was appended to this one" in record.end_note
    assert appended == after.startswith(b"\x89MCAP0\r\n")
    if appended:  # the way back to the second session that the note gives works
        assert f"tail -c +{start + 1} " in record.end_note
        assert path.read_bytes()[start:] == SANDWICH.read_bytes()


def test_replay_says_so(joined):
    path, after = joined
    result = runner.invoke(app, ["replay", str(path)])
    assert result.exit_code == 0, result.output
    assert f"note: the file holds 57 messages, but it goes on past its end: {len(after):,} byte" in result.output
    replayed = runner.invoke(app, ["replay", str(path), "--json"])
    assert json.loads(replayed.stdout)["replay"]["complete"] is False


def test_export_says_the_file_was_read_in_part(joined):
    path, after = joined
    result = runner.invoke(app, ["export", str(path)])
    assert result.exit_code == 0, result.output
    assert f"{path}: read only in part: the file holds 57 messages, but it goes on past its end" in result.output
    (row,) = csv.DictReader(io.StringIO(result.stdout))
    assert row["complete"] == "false"


def test_recover_does_not_call_it_complete_and_its_copy_says_what_was_left(joined, tmp_path):
    path, after = joined
    fixed = tmp_path / "fixed.mcap"
    result = runner.invoke(app, ["recover", str(path), str(fixed)])
    assert result.exit_code == 0, result.output
    assert "the file is complete" not in result.output
    assert f"{path}: the file holds 57 messages, but it goes on past its end: {len(after):,} byte" in result.output
    assert "marked as recovered from a file read in part" in result.output
    copy = read_session(fixed)
    assert not copy.complete and len(copy.messages) == 57
    assert "recovered (altl recover) from cat.mcap, which was read in part" in copy.end_note
    assert f"{len(after):,} byte" in copy.end_note

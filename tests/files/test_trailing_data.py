"""Bytes after a session file's MCAP footer: a second session appended (``cat a.mcap b.mcap``) or junk.

They used to be passed over without a word: replay exited 0 with no note, export said complete, and
recover said "the file is complete" and dropped the second session. Now the file is not complete and
every command names the bytes after the footer.
"""

from __future__ import annotations

import csv
import importlib.util
import io
import json
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from altl.cli.app import app
from altl.files.sessionfile import read_session

runner = CliRunner()
ROOT = Path(__file__).resolve().parents[2]
SESSIONS = ROOT / "sessions"
_spec = importlib.util.spec_from_file_location("fuzz_sessions", ROOT / "benchmarks" / "fuzz_sessions.py")
fuzz = importlib.util.module_from_spec(_spec)
sys.modules["fuzz_sessions"] = fuzz
_spec.loader.exec_module(fuzz)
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


def _record_starts(data: bytes) -> list[int]:
    """Where each top-level record of a finished MCAP file starts (its opcode, then an 8-byte length)."""
    starts, at = [], 8
    while at < len(data) - 8:
        starts.append(at)
        at += 9 + int.from_bytes(data[at + 1:at + 9], "little")
    return starts


@pytest.mark.parametrize("where", ["inside a record", "between two records"])
def test_a_cut_off_session_followed_by_another_is_read_and_recovered_alone(where, tmp_path):
    # a crash left the coffee session cut off, and the sandwich session was appended to it (cat a b > c)
    coffee = COFFEE.read_bytes()
    start = _record_starts(coffee)[len(_record_starts(coffee)) // 2]
    cut = start + 20 if where == "inside a record" else start
    path = tmp_path / "cut.mcap"
    path.write_bytes(coffee[:cut] + SANDWICH.read_bytes())
    record = read_session(path)
    assert [m["task"]["name"] for m in record.by_topic("/altl/session")] == ["serve-coffee"]
    assert not record.complete and not record.damaged
    assert (f"follow where it stops (from byte {cut} to the end), which were not read: they start as an MCAP file "
            f"does, so another file was appended to this one (tail -c +{cut + 1} gives it back)") in record.end_note
    assert ("cut off in the middle of a record" if where == "inside a record" else "stops between two records") \
        in record.end_note
    result = runner.invoke(app, ["replay", str(path)])
    assert result.exit_code == 0, result.output  # the part of the coffee session it holds replays
    fixed = tmp_path / "fixed.mcap"
    assert runner.invoke(app, ["recover", str(path), str(fixed)]).exit_code == 0
    copy = read_session(fixed)
    assert [m["task"]["name"] for m in copy.by_topic("/altl/session")] == ["serve-coffee"]
    assert len(copy.messages) == len(record.messages) and not copy.complete


def test_a_second_session_message_is_never_taken_as_this_session_s(tmp_path):
    # two sessions' messages run together in one MCAP file (no magic between them to stop at)
    records = fuzz.read_records(COFFEE) + fuzz.read_records(SANDWICH)
    path = tmp_path / "two.mcap"
    fuzz.write_records(records, path)
    record = read_session(path)
    assert len(record.by_topic("/altl/session")) == 1 and len(record.messages) == 57 and not record.complete
    assert "a second /altl/session message (another session's) and every record after it" in record.end_note
    fixed = tmp_path / "fixed.mcap"
    assert runner.invoke(app, ["recover", str(path), str(fixed)]).exit_code == 0
    assert len(read_session(fixed).by_topic("/altl/session")) == 1

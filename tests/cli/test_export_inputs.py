"""``altl export`` refuses a session file given twice, however it is written, and leaves out a copy of one: its
row would count twice."""

from __future__ import annotations

import csv
import os
import shutil
from pathlib import Path

import pytest
from typer.testing import CliRunner

from altl.cli.app import app

runner = CliRunner()
SESSIONS = Path(__file__).resolve().parents[2] / "sessions"


@pytest.fixture
def folder(tmp_path, monkeypatch):
    (tmp_path / "a").mkdir()
    shutil.copy(SESSIONS / "paper-coffee.mcap", tmp_path / "a" / "X.mcap")
    monkeypatch.chdir(tmp_path)
    return tmp_path


@pytest.mark.parametrize(("given", "message"), [
    (["a/X.mcap", "a/X.mcap", "./a/X.mcap"], "a/X.mcap is given twice"),
    (["a/X.mcap", "./a/X.mcap"], "a/X.mcap is given twice (as a/X.mcap and ./a/X.mcap)"),
    (["a/X.mcap", "a/../a/X.mcap"], "a/X.mcap is given twice (as a/X.mcap and a/../a/X.mcap)"),
    (["a/missing.mcap", "./a/missing.mcap"], "a/missing.mcap is given twice (as a/missing.mcap and ./a/missing.mcap)"),
])
def test_a_file_given_twice_is_refused_naming_both_spellings_before_any_work(folder, given, message):
    result = runner.invoke(app, ["export", *given, "--csv", "out.csv", "--queries-csv", "q.csv"])
    assert result.exit_code == 2
    assert result.output == f"altl: error: SESSION.mcap: {message}\n"
    assert not (folder / "out.csv").exists() and not (folder / "q.csv").exists()


def test_a_link_to_a_file_given_is_the_same_file(folder):
    os.symlink("X.mcap", folder / "a" / "soft.mcap")
    os.link(folder / "a" / "X.mcap", folder / "a" / "hard.mcap")
    for other in ("a/soft.mcap", "a/hard.mcap"):
        result = runner.invoke(app, ["export", "a/X.mcap", other, "--csv", "out.csv"])
        assert result.exit_code == 2
        assert result.output == f"altl: error: SESSION.mcap: a/X.mcap is given twice (as a/X.mcap and {other})\n"
    assert not (folder / "out.csv").exists()


def test_a_copy_of_a_session_file_is_left_out_and_named(folder):
    shutil.copy(folder / "a" / "X.mcap", folder / "a" / "Y.mcap")  # a backup beside it: one session, one row
    result = runner.invoke(app, ["export", "a/X.mcap", "a/Y.mcap", "--csv", "out.csv"])
    assert result.exit_code == 0, result.output
    assert ("a/Y.mcap: left out: the same bytes as a/X.mcap, which is kept: one session, counted once"
            in " ".join(result.output.split()))
    assert "wrote 1 session" in result.output
    assert len((folder / "out.csv").read_text().splitlines()) == 2  # the header and one row


def test_two_sessions_recorded_alike_are_two_rows(folder):
    # Recorded twice with the same seed, a session has the same messages but other clock readings
    for name in ("b", "c"):
        made = runner.invoke(app, ["evaluate", "coffee", "--trials", "1", "--record", name])
        assert made.exit_code == 0, made.output
    files = [str(next((folder / name).glob("*.mcap"))) for name in ("b", "c")]
    result = runner.invoke(app, ["export", *files, "--csv", "out.csv"])
    assert result.exit_code == 0, result.output
    assert "wrote 2 sessions" in result.output and "left out" not in result.output


def test_a_folder_is_its_session_files_in_name_order(folder):
    shutil.copy(SESSIONS / "paper-sandwich.mcap", folder / "a" / "W.mcap")
    result = runner.invoke(app, ["export", "a", "--csv", "out.csv"])
    assert result.exit_code == 0, result.output
    with open(folder / "out.csv", newline="") as f:
        assert [row["session_file"] for row in csv.DictReader(f)] == ["a/W.mcap", "a/X.mcap"]
    again = runner.invoke(app, ["export", "a", "a/X.mcap", "--csv", "out.csv"])  # a file of it given too
    assert again.exit_code == 2 and "a/X.mcap is given twice" in again.output
    (folder / "empty").mkdir()
    empty = runner.invoke(app, ["export", "empty"])
    assert empty.exit_code == 2
    assert empty.output == "altl: error: empty: a folder with no session files (*.mcap) in it\n"


def test_a_session_in_a_folder_whose_name_is_not_utf8_is_exported_with_the_name_escaped(tmp_path):
    # The table is written after the work: a byte the name cannot encode must not lose it (it crashed there)
    import subprocess
    import sys

    folder = os.path.join(os.fsencode(tmp_path), b"b\xffad")
    os.mkdir(folder)
    shutil.copy(SESSIONS / "paper-coffee.mcap", os.path.join(folder, b"s.mcap"))
    table = tmp_path / "e.csv"
    proc = subprocess.run([sys.executable, "-m", "altl", "export", os.path.join(folder, b"s.mcap"), "--csv",
                           str(table)], capture_output=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    rows = list(csv.DictReader(table.open(encoding="utf-8")))
    assert len(rows) == 1 and rows[0]["session_file"] == f"{tmp_path}/b\\udcffad/s.mcap"

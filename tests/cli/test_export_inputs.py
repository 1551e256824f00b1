"""``altl export`` refuses a session file given twice, however it is written: its row would count twice."""

from __future__ import annotations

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


def test_two_copies_of_one_session_are_two_files(folder):
    shutil.copy(folder / "a" / "X.mcap", folder / "a" / "Y.mcap")  # the same session, run twice: two rows
    result = runner.invoke(app, ["export", "a/X.mcap", "a/Y.mcap", "--csv", "out.csv"])
    assert result.exit_code == 0, result.output
    assert "wrote 2 sessions" in result.output

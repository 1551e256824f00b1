"""No output overwrites what a command reads, or any session file: refused before any work, exit 2."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from typer.testing import CliRunner

from altl.cli.app import app
from altl.files.sessionfile import read_session
from altl.files.taskfile import bundled_tasks_dir

runner = CliRunner()
SESSIONS = Path(__file__).resolve().parents[2] / "sessions"


@pytest.fixture
def kept(tmp_path):
    path = tmp_path / "keep.mcap"
    shutil.copy(SESSIONS / "paper-sandwich.mcap", path)
    return path


@pytest.mark.parametrize("option", ["--csv", "--queries-csv"])
def test_export_does_not_write_over_the_session_it_reads(kept, option):
    before = kept.read_bytes()
    result = runner.invoke(app, ["export", str(kept), option, str(kept)])
    assert result.exit_code == 2
    assert "is one of the files this command reads" in result.output
    assert kept.read_bytes() == before and read_session(kept).complete


@pytest.mark.parametrize("option", ["--csv", "--json", "--plot"])
def test_evaluate_does_not_write_over_a_session_file(kept, option):
    before = kept.read_bytes()
    result = runner.invoke(app, ["evaluate", "sandwich", "--trials", "1", option, str(kept)])
    assert result.exit_code == 2
    assert f"{option}: '{kept}' is a session file, and altl never overwrites one" in result.output
    assert kept.read_bytes() == before


def test_evaluate_does_not_write_over_its_task_file(tmp_path):
    shutil.copytree(bundled_tasks_dir(), tmp_path / "tasks")
    task = tmp_path / "tasks" / "sandwich.yaml"
    before = task.read_text()
    result = runner.invoke(app, ["evaluate", str(task), "--json", str(task)])
    assert result.exit_code == 2 and "is one of the files this command reads" in result.output
    assert task.read_text() == before


def test_an_existing_table_is_still_replaced(tmp_path):
    out = tmp_path / "runs.csv"
    out.write_text("old\n")
    assert runner.invoke(app, ["evaluate", "sandwich", "--trials", "1", "--csv", str(out)]).exit_code == 0
    assert out.read_text().startswith("task,")


def test_a_fifo_is_still_an_output_the_tables_can_go_to(tmp_path):
    import os
    import subprocess
    import sys
    import threading

    fifo = tmp_path / "runs.csv"
    os.mkfifo(fifo)
    got: list[bytes] = []
    reader = threading.Thread(target=lambda: got.append(fifo.read_bytes()), daemon=True)
    reader.start()
    result = subprocess.run([sys.executable, "-m", "altl", "evaluate", "sandwich", "--trials", "2", "--csv", str(fifo)],
                            capture_output=True, text=True, timeout=120)
    reader.join(timeout=30)
    assert result.returncode == 0, result.stderr
    assert got and got[0].startswith(b"task,") and got[0].count(b"\n") == 3  # the header and two runs

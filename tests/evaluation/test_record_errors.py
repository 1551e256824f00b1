"""``evaluate --record``: what goes wrong after the up-front check is still one line, for 1 and N workers."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from altl.cli.app import app
from altl.files.taskfile import bundled_tasks_dir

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
    assert result.returncode == 2, result.stderr
    assert result.stderr.strip().splitlines() == [
        f"altl: error: {taken}: already exists; altl never overwrites a session file"], result.stderr
    assert taken.read_bytes() == b"not ours"


def test_a_record_folder_given_as_a_file_is_one_line(tmp_path):
    target = tmp_path / "file"
    target.write_text("x")
    result = evaluate("--record", str(target))
    assert result.returncode == 2
    assert len(result.stderr.strip().splitlines()) == 1 and "is a file; give a folder" in result.stderr


def _named(tmp_path: Path, file: str, name: str) -> Path:
    text = (bundled_tasks_dir() / "sandwich.yaml").read_text().replace("name: make-sandwich", f"name: {name}")
    path = tmp_path / file
    blocks = bundled_tasks_dir() / "domains" / "blocks.yaml"
    path.write_text(text.replace("domain: domains/blocks.yaml", f"domain: {blocks}"))
    return path


def test_a_task_name_in_any_script_keeps_its_letters_in_the_session_names(tmp_path):
    task = _named(tmp_path, "t.yaml", '"三明治 ödd/2"')
    result = CliRunner().invoke(app, ["evaluate", str(task), "--record", str(tmp_path / "rec")])
    assert result.exit_code == 0, result.output
    assert [p.name for p in (tmp_path / "rec").iterdir()] == ["三明治-ödd-2-paper-n0-s0-t0000.mcap"]


def test_two_tasks_whose_session_names_clash_are_refused_before_any_trial(tmp_path):
    one, two = _named(tmp_path, "one.yaml", '"odd: 2"'), _named(tmp_path, "two.yaml", '"odd/2"')
    result = CliRunner().invoke(app, ["evaluate", str(one), str(two), "--record", str(tmp_path / "rec")])
    assert result.exit_code == 2
    assert result.output.strip() == (f"altl: error: --record: {one} and {two} both name their sessions 'odd-2', so "
                                     "their files would clash; give the tasks different names")
    assert not list((tmp_path / "rec").glob("*.mcap"))

"""``evaluate --record``: what goes wrong after the up-front check is still one line, for 1 and N workers."""

from __future__ import annotations

import json
import os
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


# Run in each altl process (the main one and every worker): just before a process creates its first
# session file, whichever trial's, the trial file TAKEN names is made, as another program would. The
# batch has checked every name by then, so that trial meets the file whatever order the workers take
# the trials in (and when the first file a process creates is TAKEN's own, it meets it at once).
APPEARS = r"""
import os
import re
import sys
from pathlib import Path

made = []

def _hook(event, args):
    # the first session file a process creates, whichever trial it is, makes the one of TAKEN first
    if event == "open" and isinstance(args[0], str) and args[0].endswith(".mcap") and "x" in str(args[1]):
        if made:
            return
        made.append(args[0])
        taken = Path(re.sub(r"-t\d{4}[.]mcap$", os.environ["TAKEN"] + ".mcap", args[0]))
        try:
            with open(taken, "xb") as f:
                f.write(b"not ours")
        except FileExistsError:
            pass

sys.addaudithook(_hook)
"""


def test_a_session_file_that_exists_is_refused_before_any_trial(tmp_path):
    record = tmp_path / "rec"
    record.mkdir()
    taken = record / "serve-coffee-paper-n0-s0-t0002.mcap"  # the last trial's name, made by someone else
    taken.write_bytes(b"not ours")
    out = tmp_path / "runs.json"
    result = evaluate("--record", str(record), "--json", str(out), "--csv", str(tmp_path / "runs.csv"))
    assert result.returncode == 2, result.stderr
    assert result.stderr.strip().splitlines() == [
        f"altl: error: {taken}: already exists; altl never overwrites a session file"], result.stderr
    assert [p.name for p in record.iterdir()] == [taken.name]  # no trial ran: the first two are not there
    assert taken.read_bytes() == b"not ours"
    assert not out.exists() and not (tmp_path / "runs.csv").exists()


def test_a_link_pointing_nowhere_is_a_session_file_that_exists(tmp_path):
    record = tmp_path / "rec"
    record.mkdir()
    taken = record / "serve-coffee-paper-n0-s0-t0002.mcap"
    taken.symlink_to(tmp_path / "nowhere")
    result = evaluate("--record", str(record))
    assert result.returncode == 2
    assert result.stderr.strip() == f"altl: error: {taken}: already exists; altl never overwrites a session file"
    assert [p.name for p in record.iterdir()] == [taken.name]


@pytest.mark.parametrize("workers", ["1", "2"])
def test_a_session_file_that_appears_after_the_check_keeps_the_finished_runs(tmp_path, workers):
    from altl.files.sessionfile import read_session

    (tmp_path / "sitecustomize.py").write_text(APPEARS)
    record, out = tmp_path / "rec", tmp_path / "runs.json"
    taken = record / "serve-coffee-paper-n0-s0-t0002.mcap"
    result = subprocess.run(
        [sys.executable, "-m", "altl", "evaluate", "coffee", "--trials", "3", "--record", str(record),
         "--workers", workers, "--json", str(out)], cwd=ROOT, capture_output=True, text=True, timeout=120,
        stdin=subprocess.DEVNULL,
        env={**os.environ, "PYTHONPATH": str(tmp_path), "TAKEN": "-t0002", "COLUMNS": "1000"})  # no path wrapped
    assert result.returncode == 2, result.stderr
    doc = json.loads(out.read_text())
    kept = doc["runs"]
    # the runs before the trial that failed, as one worker runs them, whatever the workers
    assert doc["partial"] is True and [r["trial"] for r in kept] == [0, 1]
    assert result.stderr.strip().splitlines()[-1] == (
        f"altl: error: {taken}: already exists; altl never overwrites a session file; "
        f"{len(kept)} of 3 runs finished and are kept"), result.stderr
    assert f"wrote {len(kept)} finished runs (partial) to {out}" in " ".join(result.stderr.split())
    assert taken.read_bytes() == b"not ours"  # someone else's: neither overwritten nor removed
    ours = sorted(p.name for p in record.iterdir() if p != taken)
    assert ours == sorted(Path(r["session_file"]).name for r in kept)
    assert all(read_session(record / name).complete for name in ours)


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


def test_two_task_files_of_one_name_are_refused_rather_than_pooled_in_one_summary_row(tmp_path):
    one, two = _named(tmp_path, "one.yaml", "twin"), _named(tmp_path, "two.yaml", "twin")
    two.write_text(two.read_text().replace("criteria: {color: red, shape: circle}", "criteria: {color: red}"))
    result = CliRunner().invoke(app, ["evaluate", str(one), str(two), "--trials", "2"], env={"COLUMNS": "300"})
    assert result.exit_code == 2
    assert result.output.strip() == (f"altl: error: TASK: {one} and {two} are both named 'twin', so the summary "
                                     "would pool their runs as one task's; give the tasks different names")


def test_a_batch_stopped_before_any_run_finished_writes_the_partial_document_with_no_runs(tmp_path):
    (tmp_path / "sitecustomize.py").write_text(APPEARS)
    record, out = tmp_path / "rec", tmp_path / "runs.json"
    taken = record / "serve-coffee-paper-n0-s0-t0000.mcap"
    result = subprocess.run(
        [sys.executable, "-m", "altl", "evaluate", "coffee", "--trials", "3", "--record", str(record),
         "--json", str(out), "--csv", str(tmp_path / "runs.csv")], cwd=ROOT, capture_output=True, text=True,
        timeout=120, stdin=subprocess.DEVNULL, env={**os.environ, "PYTHONPATH": str(tmp_path), "TAKEN": "-t0000"})
    assert result.returncode == 2, result.stderr
    assert result.stderr.strip().splitlines()[-1] == (
        f"altl: error: {taken}: already exists; altl never overwrites a session file; 0 of 3 runs finished and "
        "are kept")
    doc = json.loads(out.read_text())
    assert doc["partial"] is True and doc["runs"] == [] and doc["summary"] == []
    assert (tmp_path / "runs.csv").read_text().count("\n") == 1  # the header alone
    assert [p.name for p in record.iterdir()] == [taken.name] and taken.read_bytes() == b"not ours"


def test_evaluate_says_how_many_session_files_it_recorded_and_where(tmp_path):
    record = tmp_path / "rec"
    result = evaluate("--record", str(record))
    assert result.returncode == 0, result.stderr
    assert f"recorded 3 session files in {record}" in " ".join(result.stderr.split())
    assert len(list(record.glob("*.mcap"))) == 3

"""Plug-in code that would get out of altl's guard, installed from ``tests/plugins`` as a real package and
run through the real CLI: ``sys.exit()``, ``GeneratorExit`` and a ``KeyboardInterrupt`` of its own are
the plug-in's mistakes, one line naming it, exit 1, with everything finished written; a real Ctrl-C
while it runs still stops the command as Ctrl-C does; what it prints goes to stderr, never into the
results on stdout; one that undoes without end is stopped and named."""

from __future__ import annotations

import csv
import io
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

PLUGINS = Path(__file__).resolve().parent / "plugins"


@pytest.fixture(scope="module")
def misbehaving(tmp_path_factory) -> Path:
    """``tests/plugins/altl_misbehaving`` installed (built with hatchling, offline) into a folder of its own."""
    target = tmp_path_factory.mktemp("misbehaving")
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--no-build-isolation",
                    "--no-index", "--target", str(target), str(PLUGINS / "altl_misbehaving")], check=True,
                   capture_output=True, timeout=300)
    return target


def _altl(site: Path, *args: str, cwd: Path, stdin: str | None = None, timeout: float = 300
          ) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, COLUMNS="200")
    env.pop("ALTL_DEBUG", None)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(site), env.get("PYTHONPATH")) if p)
    return subprocess.run([sys.executable, "-m", "altl", *args], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=timeout, input=stdin)


def _last_line(result: subprocess.CompletedProcess[str]) -> str:
    """The error line that ends stderr, after no traceback."""
    assert "Traceback" not in result.stderr and "internal error" not in result.stderr, result.stderr
    line = result.stderr.strip().splitlines()[-1]
    assert line.startswith("altl: error: "), result.stderr
    return line


@pytest.mark.parametrize("workers", ["1", "2"])
def test_a_plug_in_that_calls_sys_exit_is_a_plug_in_error_and_the_outputs_are_written(misbehaving, tmp_path,
                                                                                      workers):
    # sys.exit() inside the plug-in ended evaluate with exit 0, silently, writing neither --json nor --csv
    # and leaving the unfinished trial's session file behind
    result = _altl(misbehaving, "evaluate", "sandwich", "--teacher", "exits", "--trials", "2", "--workers", workers,
                   "--json", "out.json", "--csv", "out.csv", "--record", "rec", cwd=tmp_path)
    assert result.returncode == 1, result.stderr
    line = _last_line(result)
    assert "plug-in teacher 'exits' raised SystemExit in answer(): sys.exit(0) (make-sandwich, trial " in line
    assert "0 of 2 runs finished and are kept" in line
    doc = json.loads((tmp_path / "out.json").read_text())
    assert doc["partial"] is True and doc["runs"] == []
    assert list(csv.DictReader((tmp_path / "out.csv").open())) == []  # the table, with no run in it
    assert list((tmp_path / "rec").iterdir()) == []  # no unfinished trial's file is left


@pytest.mark.parametrize(("teacher", "expected"), [
    ("gen-exit", "plug-in teacher 'gen-exit' raised GeneratorExit in answer() (make-sandwich, trial 0)"),
    ("interrupts-itself", "plug-in teacher 'interrupts-itself' raised KeyboardInterrupt in answer() "
                          "(make-sandwich, trial 0)"),
])
def test_what_a_plug_in_raises_that_is_no_exception_is_its_mistake(misbehaving, tmp_path, teacher, expected):
    # GeneratorExit went out as a traceback; a KeyboardInterrupt the plug-in raised read as Ctrl-C, exit 130
    result = _altl(misbehaving, "evaluate", "sandwich", "--teacher", teacher, cwd=tmp_path)
    assert result.returncode == 1, result.stderr
    assert expected in _last_line(result)


def test_a_real_ctrl_c_while_a_plug_in_runs_still_stops_as_ctrl_c(misbehaving, tmp_path):
    result = _altl(misbehaving, "evaluate", "sandwich", "--teacher", "ctrl-c-in-answer", "--json", "k.json",
                   cwd=tmp_path)
    assert result.returncode == 130, result.stderr
    assert _last_line(result) == "altl: error: interrupted (Ctrl-C): 0 of 1 runs finished and are kept"
    assert json.loads((tmp_path / "k.json").read_text())["partial"] is True


def test_a_taught_session_whose_strategy_calls_sys_exit_is_not_passed_by_replay(misbehaving, tmp_path):
    # teach ended with exit 0 and no word; replay then passed the file (exit 0, nothing printed), and
    # export wrote no table, with exit 0
    taught = _altl(misbehaving, "teach", "--strategy", "exits", "--out", "s.mcap", cwd=tmp_path, stdin="\n" * 8)
    assert taught.returncode == 1, taught.stderr
    said = "plug-in strategy 'exits' raised SystemExit in choose(): sys.exit(0) (make-sandwich, trial 0)"
    assert said in _last_line(taught)
    # where the session went was not said, as it is after every other stop
    assert f"{said}; the session so far is saved in {(tmp_path / 's.mcap').resolve()}" in _last_line(taught)
    replayed = _altl(misbehaving, "replay", "s.mcap", cwd=tmp_path)
    assert replayed.returncode == 1 and said in _last_line(replayed)
    exported = _altl(misbehaving, "export", "s.mcap", "--csv", "s.csv", cwd=tmp_path)
    assert exported.returncode == 1, exported.stderr
    assert f"s.mcap: left out: {said}" in exported.stderr
    assert list(csv.DictReader((tmp_path / "s.csv").open())) == []


# -- what a plug-in prints ------------------------------------------------------------------------
@pytest.mark.parametrize("workers", ["1", "2"])
def test_what_a_plug_in_prints_goes_to_stderr_not_into_the_results_on_stdout(misbehaving, tmp_path, workers):
    # print() in a plug-in went into `--json -` and `--csv -`, which no longer parsed
    shown = _altl(misbehaving, "evaluate", "sandwich", "--teacher", "chatty", "--trials", "2", "--workers", workers,
                  "--json", "-", cwd=tmp_path)
    assert shown.returncode == 0, shown.stderr
    assert [r["teacher"] for r in json.loads(shown.stdout)["runs"]] == ["chatty", "chatty"]
    assert "chatty: imported" in shown.stderr and "chatty: made" in shown.stderr and "asked: Can I use" in shown.stderr
    table = _altl(misbehaving, "evaluate", "sandwich", "--teacher", "chatty", "--trials", "2", "--workers", workers,
                  "--csv", "-", cwd=tmp_path)
    assert [row["teacher"] for row in csv.DictReader(io.StringIO(table.stdout))] == ["chatty", "chatty"]


def test_a_printing_strategy_leaves_replay_json_and_export_csv_readable(misbehaving, tmp_path):
    taught = _altl(misbehaving, "teach", "--strategy", "chatty", "--out", "s.mcap", cwd=tmp_path, stdin="\n" * 8)
    assert taught.returncode == 0, taught.stderr
    assert "choosing from" in taught.stderr and "choosing from" not in taught.stdout
    replayed = _altl(misbehaving, "replay", "s.mcap", "--json", cwd=tmp_path)
    assert replayed.returncode == 0, replayed.stderr
    assert json.loads(replayed.stdout)["strategy"] == "chatty" and "choosing from" in replayed.stderr
    exported = _altl(misbehaving, "export", "s.mcap", "--csv", "-", cwd=tmp_path)
    assert exported.returncode == 0, exported.stderr
    assert [row["strategy"] for row in csv.DictReader(io.StringIO(exported.stdout))] == ["chatty"]


# -- a teacher that undoes without end ------------------------------------------------------------
def test_a_plug_in_teacher_that_always_undoes_is_stopped_at_max_undos_and_named(misbehaving, tmp_path):
    # an undo goes back to an earlier iteration, so max_iterations never tripped: evaluate ran forever,
    # its session file growing without limit
    result = _altl(misbehaving, "evaluate", "sandwich", "--teacher", "always-undo", "--record", "rec",
                   "--json", "k.json", cwd=tmp_path, timeout=150)
    assert result.returncode == 1, result.stderr
    assert _last_line(result) == (
        "altl: error: plug-in teacher 'always-undo' undid 1000 times in one session, the most max_undos allows: a "
        "simulated teacher that keeps undoing never lets its session end (--set max_undos=N allows more, if it "
        "means to) (make-sandwich, trial 0); 0 of 1 runs finished and are kept")
    assert json.loads((tmp_path / "k.json").read_text())["partial"] is True
    assert list((tmp_path / "rec").iterdir()) == []
    capped = _altl(misbehaving, "evaluate", "sandwich", "--teacher", "always-undo", "--set", "max_undos=5",
                   "--trials", "2", "--workers", "2", cwd=tmp_path)
    assert capped.returncode == 1 and "undid 5 times in one session" in _last_line(capped)

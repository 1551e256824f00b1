"""Plug-ins as their authors get them wrong, installed from ``tests/plugins`` as real packages and run
through the real CLI: who taught is the name the user chose, everywhere it is recorded; a plug-in's
mistake is one line naming the plug-in (and the trial), exit 1; a plug-in named like a built-in one
is not used, and a warning says so."""

from __future__ import annotations

import csv
import io
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from altl.cli.app import app
from altl.files.sessionfile import read_session

PLUGINS = Path(__file__).resolve().parent / "plugins"
SESSIONS = Path(__file__).resolve().parent.parent / "sessions"


def _install(package: str, target: Path) -> Path:
    """The plug-in package ``tests/plugins/<package>`` installed (built with hatchling, offline) into ``target``."""
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--no-build-isolation",
                    "--no-index", "--target", str(target), str(PLUGINS / package)], check=True,
                   capture_output=True, timeout=300)
    return target


@pytest.fixture(scope="module")
def misbehaving(tmp_path_factory) -> Path:
    return _install("altl_misbehaving", tmp_path_factory.mktemp("misbehaving"))


@pytest.fixture(scope="module")
def shadowing(tmp_path_factory) -> Path:
    return _install("altl_shadowing", tmp_path_factory.mktemp("shadowing"))


def _altl(site: Path | None, *args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, COLUMNS="200")
    env.pop("ALTL_DEBUG", None)
    if site is not None:
        env["PYTHONPATH"] = os.pathsep.join(p for p in (str(site), env.get("PYTHONPATH")) if p)
    return subprocess.run([sys.executable, "-m", "altl", *args], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=300)


def _error_line(result: subprocess.CompletedProcess[str]) -> str:
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("altl: error: "), result.stderr
    assert "Traceback" not in result.stderr and "internal error" not in result.stderr
    return lines[0]


# -- 1. who taught: the name chosen on the command line, in every record -----------------------------
@pytest.mark.parametrize("name", ["no-kind", "other-kind"])  # inherits the oracle's kind / sets another
def test_a_plug_in_teacher_is_recorded_by_the_name_it_was_chosen_by(misbehaving, tmp_path, name):
    result = _altl(misbehaving, "evaluate", "sandwich", "--teacher", name, "--record", "rec", "--json", "k.json",
                   cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert [r["teacher"] for r in json.loads((tmp_path / "k.json").read_text())["runs"]] == [name]
    [path] = (tmp_path / "rec").glob("*.mcap")
    record = read_session(path)
    assert record.session["teacher"] == name
    assert {a["teacher"] for a in record.by_topic("/altl/answer")} == {name}
    exported = _altl(misbehaving, "export", str(path), "--csv", "-", cwd=tmp_path)
    assert exported.returncode == 0, exported.stderr
    assert [row["teacher"] for row in csv.DictReader(io.StringIO(exported.stdout))] == [name]
    replayed = _altl(misbehaving, "replay", str(path), "--json", cwd=tmp_path)
    assert replayed.returncode == 0, replayed.stderr
    assert json.loads(replayed.stdout)["teacher"] == name


@pytest.mark.parametrize("noise", ["0", "0.2"])  # answered by the plug-in itself / through the noise wrapper
def test_a_plug_in_teachers_own_teacher_id_is_recorded_as_who_taught(misbehaving, tmp_path, noise):
    result = _altl(misbehaving, "evaluate", "sandwich", "--teacher", "persona", "--noise", noise, "--record", "rec",
                   "--json", "k.json", "--csv", "k.csv", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert [r["teacher_id"] for r in json.loads((tmp_path / "k.json").read_text())["runs"]] == ["persona-7"]
    assert [row["teacher_id"] for row in csv.DictReader((tmp_path / "k.csv").open())] == ["persona-7"]
    [path] = (tmp_path / "rec").glob("*.mcap")
    assert read_session(path).session["teacher_id"] == "persona-7"
    exported = _altl(misbehaving, "export", str(path), "--csv", "-", cwd=tmp_path)
    assert [row["teacher_id"] for row in csv.DictReader(io.StringIO(exported.stdout))] == ["persona-7"]


def test_a_ctrl_c_that_python_drops_in_a_finalizer_still_stops_the_batch(misbehaving, tmp_path):
    # pymunk frees bodies in garbage-collection callbacks; a Ctrl-C landing there was printed as
    # "Exception ignored" and lost, and the batch ran to its end
    result = _altl(misbehaving, "evaluate", "sandwich", "--teacher", "ctrl-c-in-finalizer", "--trials", "3",
                   "--workers", "1", "--json", "k.json", cwd=tmp_path)
    assert result.returncode == 130, result.stderr
    assert "Exception ignored" not in result.stderr and "Traceback" not in result.stderr
    assert "interrupted (Ctrl-C): 0 of 3 runs finished and are kept" in result.stderr
    assert json.loads((tmp_path / "k.json").read_text())["partial"] is True


def test_replay_json_says_who_taught_as_the_file_records_it(tmp_path):
    runner = CliRunner()
    run = json.loads(runner.invoke(app, ["replay", str(SESSIONS / "paper-sandwich.mcap"), "--json"]).stdout)
    assert (run["teacher"], run["teacher_id"]) == ("oracle", None)  # a file altl 0.1 recorded: as it says
    out = tmp_path / "person.mcap"
    taught = runner.invoke(app, ["teach", "sandwich", "--scene", "paper", "--teacher-id", "P07", "--out", str(out)],
                           input="\n" * 8 + "q\n", env={"COLUMNS": "100"})
    assert taught.exit_code == 0, taught.output
    run = json.loads(runner.invoke(app, ["replay", str(out), "--json"]).stdout)
    assert (run["teacher"], run["teacher_id"]) == ("terminal", "P07")


# -- 2. a plug-in's mistake is the plug-in's, named as such ---------------------------------------
@pytest.mark.parametrize(("args", "expected"), [
    (["--teacher", "raiser"], "plug-in teacher 'raiser' raised ValueError in answer(): teacher boom "
                              "(make-sandwich, trial 0)"),
    (["--teacher", "says-yes-text"], "plug-in teacher 'says-yes-text' returned 'yes' from answer(), not "
                                     "Yes/No/Undo/Quit (make-sandwich, trial 0)"),
    (["--teacher", "says-none"], "plug-in teacher 'says-none' returned None from answer(), not Yes/No/Undo/Quit"),
    (["--teacher", "says-true"], "plug-in teacher 'says-true' returned True from answer(), not Yes/No/Undo/Quit"),
    (["--teacher", "bad-id"], "plug-in teacher 'bad-id' has teacher_id 7: it is None or a non-empty string"),
    (["--teacher", "id-escapes"], "plug-in teacher 'id-escapes' has teacher_id 'P\\x1b[31m07': it is None or a "
                                  "non-empty string without control characters (as --teacher-id)"),
    (["--teacher", "no-demo"], "plug-in teacher 'no-demo' returned None from demonstrate(), not a Demonstration "
                               "or Quit (make-sandwich, trial 0)"),
    (["--teacher", "no-args"], "plug-in teacher 'no-args' could not be made: NoArgs(task, options, rng) raised "
                               "TypeError"),
    (["--strategy", "not-choices"], "plug-in strategy 'not-choices' returned 'not a choice' from choose(), not "
                                    "a Choice"),
    (["--strategy", "raiser"], "plug-in strategy 'raiser' raised RuntimeError in choose(): strategy boom "
                               "(make-sandwich, trial 0)"),
    (["--strategy", "needs-args"], "plug-in strategy 'needs-args' could not be made: NeedsArgs() raised TypeError"),
    # reading an attribute runs the plug-in's code too (a property, __getattr__, __repr__): not altl's internal error
    (["--teacher", "id-raises"], "plug-in teacher 'id-raises' raised RuntimeError in teacher_id: id boom "
                                 "(make-sandwich, trial 0)"),
    (["--teacher", "getattr-raises"], "plug-in teacher 'getattr-raises' raised KeyError in teacher_id: "
                                      "'teacher_id' (make-sandwich, trial 0)"),
    (["--teacher", "says-odd"], "plug-in teacher 'says-odd' returned a _Odd whose repr() raised ValueError from "
                                "answer(), not Yes/No/Undo/Quit"),
    (["--strategy", "asks-raises"], "plug-in strategy 'asks-raises' raised RuntimeError in asks: asks boom"),
    # every field of a demonstration is checked where demonstrate() returns: a wrong object or point was
    # altl's internal error deep in the learner, or an input error (exit 2) naming no plug-in
    (["--teacher", "codes-out-of-range"], "plug-in teacher 'codes-out-of-range' returned a Demonstration from "
                                          "demonstrate() that cannot be used: placements[0].obj.codes is (99, 99, 99): "
                                          "the color index 99 is not from 0 to 3 (make-sandwich, trial 0)"),
    (["--teacher", "codes-too-few"], "plug-in teacher 'codes-too-few' returned a Demonstration from demonstrate() "
                                     "that cannot be used: placements[0].obj.codes is (0,): a tuple of one value index "
                                     "for each of the domain's 3 attributes (make-sandwich, trial 0)"),
    (["--teacher", "settled-nan"], "plug-in teacher 'settled-nan' returned a Demonstration from demonstrate() that "
                                   "cannot be used: placements[0].settled is (nan, inf): a tuple of two finite "
                                   "numbers (x, z) in cm (make-sandwich, trial 0)"),
    (["--teacher", "not-an-object"], "plug-in teacher 'not-an-object' returned a Demonstration from demonstrate() "
                                     "that cannot be used: placements[0].obj is 'bread', not a SceneObject"),
    (["--teacher", "settled-text"], "plug-in teacher 'settled-text' returned a Demonstration from demonstrate() "
                                    "that cannot be used: placements[0].settled is 'here': a tuple of two finite"),
    (["--teacher", "snapshot-text"], "plug-in teacher 'snapshot-text' returned a Demonstration from demonstrate() "
                                     "that cannot be used: snapshots[0] is 'snapshot', not a TableSnapshot"),
    # a reply of the right class is checked inside too, and what the check runs of the plug-in's code is its own
    (["--teacher", "yes-says-maybe"], "plug-in teacher 'yes-says-maybe' returned _Maybe(seconds=None) from "
                                      "answer(): a Yes's value is True and a No's False (make-sandwich, trial 0)"),
    (["--strategy", "eq-raises"], "plug-in strategy 'eq-raises' raised RuntimeError in choose(): eq boom "
                                  "(make-sandwich, trial 0)"),
    # what an exception says is the plug-in's code too: a __str__ (and __repr__) that raises is named, not
    # altl's internal error; a message of many lines is one line, its control characters escaped
    (["--teacher", "str-raises"], "plug-in teacher 'str-raises' raised _StrRaises in answer(): its str() raised "
                                  "RuntimeError (make-sandwich, trial 0)"),
    (["--teacher", "repr-raises"], "plug-in teacher 'repr-raises' raised _ReprRaises in answer(): its str() raised "
                                   "RuntimeError (make-sandwich, trial 0)"),
    (["--teacher", "escapes-error"], "plug-in teacher 'escapes-error' raised ValueError in answer(): "
                                     "line1\\nline2\\x00\\x1b[31m (make-sandwich, trial 0)"),
])
def test_a_plug_in_mistake_is_one_line_naming_the_plug_in(misbehaving, tmp_path, args, expected):
    result = _altl(misbehaving, "evaluate", "sandwich", "--seed", "3", *args, cwd=tmp_path)
    assert result.returncode == 1
    assert expected in _error_line(result)


def test_a_huge_exception_message_is_cut(misbehaving, tmp_path):
    result = _altl(misbehaving, "evaluate", "sandwich", "--teacher", "huge-error", cwd=tmp_path)  # 5 million x
    assert result.returncode == 1
    line = _error_line(result)
    assert "plug-in teacher 'huge-error' raised ValueError in answer(): xxx" in line
    assert "x… (make-sandwich, trial 0)" in line and len(line) < 600


def test_in_workers_too(misbehaving, tmp_path):
    result = _altl(misbehaving, "evaluate", "sandwich", "--teacher", "says-true", "--trials", "3", "--workers", "2",
                   cwd=tmp_path)
    assert result.returncode == 1
    line = _error_line(result)
    assert "plug-in teacher 'says-true' returned True from answer()" in line and "--debug" not in line


def test_debug_shows_the_traceback_of_what_the_plug_in_raised(misbehaving, tmp_path):
    plain = _altl(misbehaving, "evaluate", "sandwich", "--teacher", "raiser", cwd=tmp_path)
    assert "run again with --debug after 'altl' for the plug-in's traceback" in _error_line(plain)
    debug = _altl(misbehaving, "--debug", "evaluate", "sandwich", "--teacher", "raiser", cwd=tmp_path)
    assert debug.returncode == 1
    assert "Traceback" in debug.stderr and "altl_misbehaving" in debug.stderr  # the plug-in's own frame
    assert "ValueError: teacher boom" in debug.stderr
    assert debug.stderr.strip().splitlines()[-1].startswith("altl: error: plug-in teacher 'raiser' raised ValueError")


# -- 3. a plug-in teacher that quits is not given the oracle's advice ------------------------------
def test_a_plug_in_teacher_that_quits_gets_no_advice_about_demonstrations(misbehaving, tmp_path):
    result = _altl(misbehaving, "evaluate", "sandwich", "--teacher", "quitter", "--trials", "2", cwd=tmp_path)
    assert result.returncode == 1
    line = result.stderr.strip().splitlines()[-1]
    assert line.endswith("2 of 2 runs stopped because the simulated teacher did; the first, make-sandwich paper "
                         "trial 0: bored"), line


def test_a_plug_in_teachers_reason_for_quitting_is_shown_as_one_line_and_recorded_whole(misbehaving, tmp_path):
    # "line1\nline2\x00\x1b[31m" was printed raw: three lines, a NUL and an escape sequence the terminal obeyed
    result = _altl(misbehaving, "evaluate", "sandwich", "--teacher", "quits-escapes", "--json", "k.json",
                   "--record", "rec", cwd=tmp_path)
    assert result.returncode == 1
    assert result.stderr.splitlines() == [
        "wrote 1 run to k.json",  # a run the teacher stopped is not also one that "did not converge"
        "recorded 1 session file in rec",
        "altl: error: 1 of 1 runs stopped because the simulated teacher did; the first, make-sandwich paper trial 0: "
        "line1\\nline2\\x00\\x1b[31m"]
    assert json.loads((tmp_path / "k.json").read_text())["runs"][0]["stopped_by"] == "teacher: line1\nline2\x00\x1b[31m"
    [path] = (tmp_path / "rec").glob("*.mcap")
    [quit_] = [a for a in read_session(path).by_topic("/altl/answer") if a["kind"] == "quit"]
    assert quit_["reason"] == "line1\nline2\x00\x1b[31m"
    replayed = _altl(misbehaving, "replay", str(path), cwd=tmp_path)
    assert replayed.returncode == 0, replayed.stderr
    assert "the teacher ended the session (line1\\nline2\\x00\\x1b[31m)" in replayed.stdout
    assert "\x1b" not in replayed.stdout and "\x00" not in replayed.stdout


def test_a_huge_reason_for_quitting_is_cut_where_it_is_shown(misbehaving, tmp_path):
    # a reason of 5 million characters was a 5 MB line on stderr, and again on stdout in replay's notes
    result = _altl(misbehaving, "evaluate", "sandwich", "--teacher", "quits-huge", "--json", "k.json",
                   "--record", "rec", cwd=tmp_path)
    assert result.returncode == 1
    line = result.stderr.splitlines()[-1]
    assert line.startswith("altl: error: 1 of 1 runs stopped because") and line.endswith("xxx…")
    assert len(result.stderr) < 2000
    assert json.loads((tmp_path / "k.json").read_text())["runs"][0]["stopped_by"] == "teacher: " + "x" * 5_000_000
    [path] = (tmp_path / "rec").glob("*.mcap")
    replayed = _altl(misbehaving, "replay", str(path), cwd=tmp_path)
    assert replayed.returncode == 0, replayed.stderr
    assert "the teacher ended the session" in replayed.stdout and "xxx…)" in replayed.stdout
    assert len(replayed.stdout) < 20_000


# -- 4. a plug-in named like a built-in one --------------------------------------------------------
def test_a_plug_in_named_like_a_built_in_is_not_used_and_a_warning_says_so(shadowing, tmp_path):
    result = _altl(shadowing, "evaluate", "sandwich", "--strategy", "paper", "--teacher", "oracle", "--csv", "r.csv",
                   cwd=tmp_path)
    assert result.returncode == 0, result.stderr  # the built-ins ran: the plug-ins raise when used
    warnings = [line for line in result.stderr.splitlines() if line.startswith("altl: warning:")]
    assert warnings == [
        "altl: warning: the plug-in strategy 'paper' of altl-shadowing-plugins 0.2.0 is not used: altl's built-in "
        "strategy 'paper' has that name and wins (rename the entry point)",
        "altl: warning: the plug-in teacher 'oracle' of altl-shadowing-plugins 0.2.0 is not used: altl's built-in "
        "teacher 'oracle' has that name and wins (rename the entry point)",
    ]
    replayed = _altl(shadowing, "replay", str(SESSIONS / "paper-sandwich.mcap"), cwd=tmp_path)
    assert replayed.returncode == 0 and "strategy 'paper' of altl-shadowing-plugins" in replayed.stderr
    assert "altl: warning" not in _altl(shadowing, "validate", "sandwich", cwd=tmp_path).stderr  # no names used

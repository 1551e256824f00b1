"""Human studies: who taught and how long each answer took, recorded by ``altl teach`` and read
back by ``altl export`` (cut-off files too) into the tables of ``altl evaluate``."""

from __future__ import annotations

import io
import json
import os
import pty
import re
import select
import shutil
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import pandas as pd
import pytest
from rich.console import Console
from typer.testing import CliRunner

from altl.cli.app import app
from altl.cli.terminal import TerminalTeacher
from altl.files.sessionfile import read_session
from altl.teachers import LabelQuestion, No, Quit, Yes

runner = CliRunner()
SESSIONS = Path(__file__).resolve().parents[2] / "sessions"
DEMOS = "\n" * 8  # accept the task file's two demonstrations, step by step


def _timed_teacher(sandwich, lines: list[str], ticks: list[float]) -> TerminalTeacher:
    pending, clock = iter(lines), iter(ticks)
    console = Console(file=io.StringIO(), width=80, color_system=None)
    return TerminalTeacher(sandwich, sandwich.scenes["paper"], console, read=lambda: next(pending),
                           clock=lambda: next(clock))


def test_an_answer_carries_the_seconds_from_the_question_shown_to_the_answer(sandwich):
    question = LabelQuestion(action=0, text="Can I use object 4?", obj=sandwich.scenes["paper"][3])
    teacher = _timed_teacher(sandwich, ["maybe", "?", "n"], [100.0, 107.25])  # shown at 100, answered at 107.25
    answer = teacher.answer(question)
    assert isinstance(answer, No) and answer.seconds == 7.25  # the re-prompt and the help count too
    assert answer == No()  # the time is not part of what was answered: a replay gives the same answer


def test_quit_carries_no_time(sandwich):
    question = LabelQuestion(action=0, text="Can I use object 4?", obj=sandwich.scenes["paper"][3])
    assert _timed_teacher(sandwich, ["q"], [1.0, 2.0]).answer(question) == Quit("quit")


def _teach(tmp_path: Path, answers: str, *args: str) -> Path:
    out = tmp_path / "s.mcap"
    result = runner.invoke(app, ["teach", *args, "--out", str(out)], input=answers, env={"COLUMNS": "100"})
    assert result.exit_code == 0, result.output
    return out


_ESCAPE = re.compile(r"\x1b\[[0-9;?]*[A-Za-z]")  # a terminal's colours and cursor moves


def _teach_at_a_terminal(tmp_path: Path, lines: list[str], *args: str) -> Path:
    return _terminal_session(tmp_path, lines, *args)[0]


def _terminal_session(tmp_path: Path, lines: list[str], *args: str) -> tuple[Path, str]:
    """``altl teach`` at a real terminal (a pseudo-terminal), each of ``lines`` typed once its prompt is
    up, as a person types (a line holding a newline is typed in one burst, one ending in Ctrl-D ends so);
    the file and the screen."""
    out = tmp_path / "s.mcap"
    keyboard, child = pty.openpty()
    process = subprocess.Popen([sys.executable, "-m", "altl", "teach", *args, "--out", str(out)], stdin=child,
                               stdout=child, stderr=child, env={**os.environ, "COLUMNS": "100"})
    os.close(child)
    screen = b""

    def prompts() -> int:  # a question ends "[y/n/?/u/q] " (a contradiction's "[y/n/?/q] "), a step "]: "
        text = _ESCAPE.sub("", screen.decode(errors="replace"))
        return text.count("[y/n/?/u/q] ") + text.count("[y/n/?/q] ") + text.count("]: ")

    def read(until: Callable[[], bool]) -> None:
        nonlocal screen
        end = time.monotonic() + 60
        while not until() and time.monotonic() < end:
            if select.select([keyboard], [], [], 0.2)[0]:
                try:
                    chunk = os.read(keyboard, 65536)
                except OSError:  # the program ended: the terminal is closed
                    return
                screen += chunk
        if not until() and process.poll() is None:  # a prompt the count missed would type ahead of it
            raise AssertionError(f"nothing to answer after 60 s: {screen.decode(errors='replace')[-300:]!r}")
    try:
        for k, line in enumerate(lines):
            read(lambda k=k: prompts() > k)
            os.write(keyboard, line.encode() + (b"" if line.endswith("\x04") else b"\n"))  # Ctrl-D ends it
        read(lambda: process.poll() is not None)
        process.wait(timeout=60)
    finally:
        process.kill()
        os.close(keyboard)
    return out, _ESCAPE.sub("", screen.decode(errors="replace"))


def test_teach_at_a_terminal_records_the_teacher_id_and_every_answers_time_and_still_replays(tmp_path):
    out = _teach_at_a_terminal(tmp_path, [""] * 8 + ["y", "y", "q"], "--teacher-id", "P07")
    record = read_session(out)
    assert record.session["teacher_id"] == "P07" and record.session["teacher"] == "terminal"
    answers = [a for a in record.by_topic("/altl/answer") if a["kind"] in ("label", "feature", "location")]
    assert len(answers) == 2 and all(a["seconds"] > 0 for a in answers)
    result = runner.invoke(app, ["replay", str(out)])
    assert result.exit_code == 0, result.output  # the person's clock is not compared



def test_at_a_terminal_an_answer_typed_ahead_does_not_answer_the_next_question(tmp_path):
    # "y" and "n" in one burst at the first question: the "n" answered the next one, which the
    # participant never saw, in 0.003 s
    out, screen = _terminal_session(tmp_path, [""] * 8 + ["y\nn", "q"], "--teacher-id", "P07")
    answers = [a for a in read_session(out).by_topic("/altl/answer") if a["kind"] != "demo"]
    assert [a["kind"] for a in answers] == ["label", "quit"], answers
    assert answers[0]["answer"] is True
    assert "(what was typed before this prompt appeared is left out: answer here)" in screen



def test_at_a_terminal_ctrl_d_after_a_step_typed_hands_on_the_whole_step(tmp_path):
    # Ctrl-D twice after "4 @ 12": input() dropped the last character, and the tile went down at x = 1
    out, screen = _terminal_session(tmp_path, ["4 @ 12\x04\x04"] + [""] * 7 + ["q"])
    steps = read_session(out).by_topic("/altl/demonstration")[0]["steps"]
    assert [s["commanded"][0] for s in steps] == [12.0, 0.0, 0.0, 0.0]
    assert "[large blue rectangle (new)]: 4 @ 12\r\n" in screen  # what follows starts a line of its own


def test_answers_read_from_a_script_are_not_timed(tmp_path):
    out = _teach(tmp_path, DEMOS + "y\n" * 40, "--teacher-id", "P07")
    answers = [a for a in read_session(out).by_topic("/altl/answer") if a["kind"] != "quit"]
    assert answers and all(a.get("seconds") is None for a in answers)


def test_an_empty_teacher_id_is_refused(tmp_path):
    result = runner.invoke(app, ["teach", "--teacher-id", " ", "--out", str(tmp_path / "s.mcap")], input="")
    assert result.exit_code == 2 and "--teacher-id" in result.output
    assert not (tmp_path / "s.mcap").exists()


@pytest.mark.parametrize("teacher_id", ["P\x1b[31m07", "P07\n", "P\tO7", "P\udcff07"])  # the last: byte 0xff
def test_a_teacher_id_with_a_control_character_is_refused(tmp_path, teacher_id):
    # it was recorded and printed raw by replay: an escape sequence the terminal obeyed
    result = runner.invoke(app, ["teach", "--teacher-id", teacher_id, "--out", str(tmp_path / "s.mcap")], input="")
    assert result.exit_code == 2, result.output
    [line] = result.output.splitlines()
    assert line.startswith("altl: error: --teacher-id: must not hold a control character") and "\x1b" not in line
    assert not (tmp_path / "s.mcap").exists()


def test_replay_refuses_a_recorded_teacher_id_with_an_escape_naming_the_field(sandwich, tmp_path, monkeypatch):
    # a file from elsewhere (written by another program, or an altl that took any --teacher-id) may hold one:
    # refused as --teacher-id and a task file's names are, never shown or exported
    monkeypatch.setattr("altl.sessions.loop.teacher_id_of", lambda teacher: getattr(teacher, "teacher_id", None))
    from altl.core.options import task_options
    from altl.core.rngs import make_rngs
    from altl.files.recording import recorded_session
    from altl.sessions.loop import Session
    from altl.sessions.runs import SessionConfig
    from altl.sessions.wire import EventRecorder

    lines = iter([""] * 8 + ["q"])
    console = Console(file=io.StringIO(), width=80, color_system=None)
    teacher = TerminalTeacher(sandwich, sandwich.scenes["paper"], console, read=lambda: next(lines),
                              teacher_id="P\x1b[31m07")
    config = SessionConfig(sandwich, "paper", sandwich.scenes["paper"], task_options(sandwich, {}), seed=0)
    with recorded_session(tmp_path / "s.mcap") as emit:
        Session(config, teacher, make_rngs(0), EventRecorder(emit)).run()
    result = runner.invoke(app, ["replay", str(tmp_path / "s.mcap")], env={"COLUMNS": "200"})
    assert result.exit_code == 2, result.output
    assert ("message 1 (/altl/session) is malformed: teacher_id: must not be empty or hold a control character "
            "(a newline, a tab, an escape), got 'P\\x1b[31m07'") in " ".join(result.output.split())
    assert "\x1b" not in result.output


def test_export_gives_one_row_per_session_with_teacher_id_and_response_times(tmp_path):
    studied = _teach_at_a_terminal(tmp_path, [""] * 8 + ["y", "y", "q"], "--teacher-id", "P07")
    old = SESSIONS / "paper-sandwich.mcap"  # recorded before teacher ids and response times existed
    result = runner.invoke(app, ["export", str(studied), str(old), "--csv", str(tmp_path / "s.csv"),
                                 "--queries-csv", str(tmp_path / "q.csv")])
    assert result.exit_code == 0, result.output
    sessions = pd.read_csv(tmp_path / "s.csv")
    assert len(sessions) == 2
    mine, paper = sessions.iloc[0], sessions.iloc[1]
    assert mine["teacher_id"] == "P07" and mine["teacher"] == "terminal"
    record = read_session(studied)
    timed = [a["seconds"] for a in record.by_topic("/altl/answer") if a.get("seconds") is not None]
    assert mine["answers_timed"] == len(timed) and mine["response_seconds_mean"] >= 0
    assert pd.isna(paper["teacher_id"]) and pd.isna(paper["response_seconds_mean"]) and paper["answers_timed"] == 0
    assert (paper["answers_label"], paper["answers_feature"], paper["converged"]) == (3, 4, True)  # its replay --json
    questions = pd.read_csv(tmp_path / "q.csv")
    ours = questions[questions["teacher_id"] == "P07"]
    answered = ours[ours["kind"] != "demo"]
    assert answered["response_seconds"].notna().all() and len(answered) == mine["answers_total"] - mine["answers_demo"]


def _recorded_span(path: Path) -> float:
    """From the first message's log time to the last's, in seconds, as mcap's own reader gives them."""
    from mcap.reader import make_reader

    with open(path, "rb") as f:
        times = [message.log_time for _, _, message in make_reader(f).iter_messages()]
    return (max(times) - min(times)) / 1e9


def test_export_and_replay_give_a_session_its_own_time_not_the_replays(tmp_path):
    studied = _teach_at_a_terminal(tmp_path, [""] * 8 + ["y", "y", "q"], "--teacher-id", "P07")
    paper = SESSIONS / "paper-sandwich.mcap"  # a simulated session, recorded long ago
    result = runner.invoke(app, ["export", str(studied), str(paper), "--csv", str(tmp_path / "s.csv")])
    assert result.exit_code == 0, result.output
    exported = pd.read_csv(tmp_path / "s.csv")
    for k, path in enumerate((studied, paper)):
        assert exported.iloc[k]["seconds"] == pytest.approx(_recorded_span(path), abs=1e-6)
        replayed = runner.invoke(app, ["replay", str(path), "--json"])
        assert replayed.exit_code == 0, replayed.output
        run = json.loads(replayed.stdout)
        assert run["seconds"] == pytest.approx(_recorded_span(path), abs=1e-6)
        assert run["physics_seconds"] is None  # the file does not record it
        assert run["replay"]["seconds"] >= run["replay"]["physics_seconds"] >= 0  # the replay's own clock


def test_an_answer_taken_back_is_timed_in_neither_table_and_one_given_again_keeps_its_time(tmp_path):
    # label y, location y; u (takes the location back, the label is given again by the robot); location y;
    # feature y; u (takes the feature back, never answered again); q
    studied = _teach_at_a_terminal(tmp_path, [""] * 8 + ["y", "y", "u", "y", "y", "u", "q"])
    answers = [a for a in read_session(studied).by_topic("/altl/answer") if a["kind"] not in ("undo", "quit")]
    assert [(a["kind"], bool(a.get("repeated")), a.get("seconds") is not None) for a in answers] == [
        ("label", False, True), ("location", False, True), ("label", True, False), ("location", False, True),
        ("feature", False, True)]
    standing = [answers[0]["seconds"], answers[3]["seconds"]]  # the first label, the second location
    result = runner.invoke(app, ["export", str(studied), "--csv", str(tmp_path / "s.csv"),
                                 "--queries-csv", str(tmp_path / "q.csv")])
    assert result.exit_code == 0, result.output
    session = pd.read_csv(tmp_path / "s.csv").iloc[0]
    timed = pd.read_csv(tmp_path / "q.csv")["response_seconds"].dropna()
    assert session["answers_timed"] == len(timed) == 2
    assert sorted(timed) == pytest.approx(sorted(standing))
    assert session["response_seconds_mean"] == pytest.approx(sum(standing) / 2) == pytest.approx(timed.mean())


def test_the_sessions_table_times_the_answers_the_questions_table_has(tmp_path):
    # a second demonstration that contradicts the first, kept (y: a timed answer, but no question); y; q
    studied = _teach_at_a_terminal(tmp_path, [""] * 4 + ["small red circle"] + [""] * 3 + ["y", "y", "q"])
    kinds = [a["kind"] for a in read_session(studied).by_topic("/altl/answer") if a.get("seconds") is not None]
    assert kinds[0] == "contradiction" and len(kinds) >= 2
    result = runner.invoke(app, ["export", str(studied), "--csv", str(tmp_path / "s.csv"),
                                 "--queries-csv", str(tmp_path / "q.csv")])
    assert result.exit_code == 0, result.output
    session = pd.read_csv(tmp_path / "s.csv").iloc[0]
    timed = pd.read_csv(tmp_path / "q.csv")["response_seconds"].dropna()
    assert session["answers_timed"] == len(timed) == len(kinds) - 1
    assert session["response_seconds_mean"] == pytest.approx(timed.mean())


def test_export_reads_a_cut_off_session_in_part_and_says_so(tmp_path):
    whole = SESSIONS / "paper-sandwich.mcap"
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(whole.read_bytes()[: whole.stat().st_size // 2])
    shutil.copy(whole, tmp_path / "whole.mcap")
    result = runner.invoke(app, ["export", str(cut), str(tmp_path / "whole.mcap"), "--csv", str(tmp_path / "s.csv")])
    assert result.exit_code == 0, result.output
    assert "cut.mcap: read only in part" in result.output
    rows = pd.read_csv(tmp_path / "s.csv")
    assert list(rows["complete"]) == [False, True]
    assert rows.iloc[0]["answers_total"] < rows.iloc[1]["answers_total"]


def test_export_names_a_file_it_cannot_read_and_exports_the_rest(tmp_path):
    (tmp_path / "junk.mcap").write_text("not a session")
    result = runner.invoke(app, ["export", str(tmp_path / "junk.mcap"), str(SESSIONS / "paper-coffee.mcap"),
                                 "--csv", str(tmp_path / "s.csv")])
    assert result.exit_code == 1 and "junk.mcap: left out" in result.output
    assert list(pd.read_csv(tmp_path / "s.csv")["task"]) == ["serve-coffee"]


def test_export_without_an_output_writes_the_sessions_table_to_stdout():
    import csv
    import io

    result = runner.invoke(app, ["export", str(SESSIONS / "paper-coffee.mcap"), str(SESSIONS / "paper-sandwich.mcap")])
    assert result.exit_code == 0, result.output
    rows = list(csv.DictReader(io.StringIO(result.stdout)))
    assert [(r["task"], r["seed"]) for r in rows] == [("serve-coffee", "316"), ("make-sandwich", "2370")]


def test_yes_with_a_time_is_still_yes():
    assert Yes(seconds=3.5) == Yes() and Yes(seconds=3.5).seconds == 3.5


def test_a_table_written_to_stdout_is_the_file_alone(tmp_path):
    """``--csv -`` gives what ``--csv FILE`` writes, on stdout with nothing else, so it pipes into pandas."""
    sessions = [str(SESSIONS / "paper-coffee.mcap"), str(SESSIONS / "paper-sandwich.mcap")]
    for option in ("--csv", "--queries-csv"):
        done = subprocess.run([sys.executable, "-m", "altl", "export", *sessions, option, "-"], capture_output=True,
                              text=True, timeout=120)
        assert done.returncode == 0, done.stderr
        assert runner.invoke(app, ["export", *sessions, option, str(tmp_path / "t.csv")]).exit_code == 0
        piped, written = pd.read_csv(io.StringIO(done.stdout)), pd.read_csv(tmp_path / "t.csv")
        assert len(piped) >= 2 and piped.equals(written)  # seconds too: the sessions' own, from their files
        assert "to stdout" in done.stderr
    done = subprocess.run([sys.executable, "-m", "altl", "evaluate", "coffee", "--trials", "2", "--csv", "-"],
                          capture_output=True, text=True, timeout=120)
    table = pd.read_csv(io.StringIO(done.stdout))  # no summary table around it
    assert done.returncode == 0 and list(table["trial"]) == [0, 1] and "wrote the runs table to stdout" in done.stderr


def test_two_tables_cannot_share_stdout(tmp_path):
    result = runner.invoke(app, ["evaluate", "coffee", "--json", "-", "--csv", "-"])
    assert result.exit_code == 2
    assert result.output.strip() == "altl: error: --csv: only one output can be '-' (stdout), not --json and --csv"
    result = runner.invoke(app, ["export", str(SESSIONS / "paper-coffee.mcap"), "--csv", "-", "--queries-csv", "-"])
    assert result.exit_code == 2 and "not --csv and --queries-csv" in result.output
    assert not Path("-").exists()


def test_the_two_tables_cannot_share_a_file(tmp_path):
    same = str(tmp_path / "t.csv")
    result = runner.invoke(app, ["export", str(SESSIONS / "paper-coffee.mcap"), "--csv", same, "--queries-csv", same])
    assert result.exit_code == 2 and "--csv and --queries-csv would both write" in result.output
    assert not (tmp_path / "t.csv").exists()


def test_a_session_made_with_a_strategy_not_installed_is_left_out_naming_it_and_the_file_once(tmp_path):
    from altl.core.options import task_options
    from altl.core.rngs import make_rngs
    from altl.files.recording import recorded_session
    from altl.files.taskfile import load_task, resolve_task
    from altl.learning.strategies import STRATEGIES, get_strategy, register_strategy
    from altl.sessions.loop import Session
    from altl.sessions.replay import replay
    from altl.sessions.runs import SessionConfig
    from altl.sessions.wire import EventRecorder
    from altl.teachers import OracleTeacher

    sandwich = load_task(resolve_task("sandwich"))
    register_strategy("mine", type(get_strategy("paper")))
    path = tmp_path / "mine.mcap"
    try:
        config = SessionConfig(sandwich, "paper", sandwich.scenes["paper"], task_options(sandwich), strategy="mine")
        rngs = make_rngs(0)
        with recorded_session(path) as emit:
            Session(config, OracleTeacher(sandwich, config.options, rngs.teacher), rngs, EventRecorder(emit)).run()
        assert replay(path).ok  # where the strategy is known, the file replays
    finally:
        STRATEGIES.pop("mine", None)
    result = runner.invoke(app, ["export", str(path), "--csv", str(tmp_path / "out.csv")])
    assert result.exit_code == 1
    assert result.output.count(str(path)) == 1
    assert "made with the strategy 'mine', which is not installed here" in result.output


def test_export_notes_a_teacher_who_taught_the_same_condition_twice_and_keeps_both_rows(tmp_path):
    answers = "\n" * 8 + "y\nq\n"  # both demonstrations, one answer, quit
    made = {}
    # taught in this order, named so that export reads the second P07 first: the note goes by the recording
    for name, args in {"b-P07": ["--teacher-id", "P07"], "a-P07": ["--teacher-id", "P07"],
                       "c-P07-random": ["--teacher-id", "P07", "--strategy", "random"],
                       "d-P08": ["--teacher-id", "P08"]}.items():
        made[name] = tmp_path / f"{name}.mcap"
        taught = runner.invoke(app, ["teach", *args, "--out", str(made[name])], input=answers)
        assert taught.exit_code == 0, taught.output
    table = tmp_path / "sessions.csv"
    result = runner.invoke(app, ["export", str(tmp_path), "--csv", str(table)])
    assert result.exit_code == 0, result.output
    text = " ".join(result.output.split())
    assert (f"{made['a-P07']}: recorded after {made['b-P07']}, with the same teacher_id (P07) and condition (task, "
            "strategy, scene, seed and settings): both rows are kept") in text
    assert text.count("the same teacher_id") == 1  # another strategy is another condition, another id another person
    assert "wrote 4 sessions" in text and len(table.read_text().splitlines()) == 5


def test_export_plots_the_sessions_as_evaluate_plots_runs(tmp_path):
    import csv

    pytest.importorskip("matplotlib")
    made = [_teach(tmp_path / name, "\n" * 8 + "y\n" * 40, "--teacher-id", name) for name in ("P1", "P2")]
    figure = tmp_path / "study.png"
    result = runner.invoke(app, ["export", *map(str, made), "--plot", str(figure)])
    assert result.exit_code == 0, result.output
    assert f"wrote {figure} and the data behind it, {tmp_path / 'study.csv'}" in " ".join(result.output.split())
    assert figure.read_bytes().startswith(b"\x89PNG")
    with open(tmp_path / "study.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert {r["task"] for r in rows} == {"make-sandwich"} and {r["n"] for r in rows if r["x"] == "0"} == {"2"}
    assert not (tmp_path / "sessions.csv").exists() and "wrote 2 sessions to stdout" not in result.output
    bad = runner.invoke(app, ["export", *map(str, made), "--plot", str(tmp_path / "study.xyz")])
    assert bad.exit_code == 2 and "the suffix names no picture format" in bad.output

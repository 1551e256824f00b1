"""``altl teach`` as a person (or a script) uses it, and its sessions replayed."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from altl.cli.app import app
from altl.files.sessionfile import read_session

runner = CliRunner()
DEMOS = "\n" * 8  # accept the task file's two demonstrations, step by step
PROMPT = "[y/n/?/u/q] "


def _teach(tmp_path: Path, answers: str, *args: str):
    out = tmp_path / "s.mcap"
    result = runner.invoke(app, ["teach", *args, "--out", str(out)], input=answers, env={"COLUMNS": "100"})
    return result, out


def _replay_json(path: Path) -> dict:
    result = runner.invoke(app, ["replay", str(path), "--json"])
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


def test_piped_session_learns_and_replays_exactly(tmp_path):
    # Answer every question truthfully for the sandwich by asking the oracle's ground truth? A person
    # would; here a scripted "yes" to everything is enough to drive the robot to one hypothesis each.
    result, out = _teach(tmp_path, DEMOS + "y\n" * 40)
    assert result.exit_code == 0, result.output
    assert "Can I use object" in result.output or "Does the" in result.output
    assert " go here for " in result.output and " x = " in result.output
    assert "No more questions" in result.output and str(out) in result.output
    run = _replay_json(out)
    assert run["replay"]["matches"] and run["converged"]
    assert run["version_space"][:3] == [296, 28, 12]


def test_quit_saves_and_says_where_it_stopped(tmp_path):
    result, out = _teach(tmp_path, DEMOS + "y\ny\nq\n")
    assert result.exit_code == 0, result.output
    assert "ended by the teacher (quit)" in result.output
    record = read_session(out)
    assert record.complete
    answers = [a for a in record.by_topic("/altl/answer") if a["kind"] in ("label", "feature", "location")]
    assert len(answers) == 2
    assert runner.invoke(app, ["replay", str(out)]).exit_code == 0


def test_end_of_input_saves_the_session(tmp_path):
    result, out = _teach(tmp_path, DEMOS + "n\n")
    assert result.exit_code == 0, result.output
    assert "end of input" in result.output
    record = read_session(out)
    assert record.complete
    last = record.by_topic("/altl/answer")[-1]
    assert last["kind"] == "quit" and "end of input" in last["reason"]


def test_a_quit_is_recorded_and_replays_as_the_teachers(tmp_path):
    result, out = _teach(tmp_path, DEMOS + "q\n")
    assert result.exit_code == 0, result.output
    replayed = runner.invoke(app, ["replay", str(out)])
    assert replayed.exit_code == 0, replayed.output
    assert "the teacher ended the session (quit)" in replayed.output
    assert _replay_json(out)["stopped_by"] == "teacher: quit"


def test_quitting_instead_of_a_demonstration_asked_for_counts_no_demonstration(tmp_path):
    result, out = _teach(tmp_path, "\n\nq\n", "--demos", "0")  # the first demonstration left unfinished
    assert result.exit_code == 0, result.output
    assert "after 0 questions answered" in result.output
    run = _replay_json(out)
    assert run["queries"]["demo"] == 0 and run["trace"][0]["query"]["kind"] == "demo"
    assert run["trace"][0]["answer"] is None and run["stopped_by"] == "teacher: quit"
    table = runner.invoke(app, ["replay", str(out)], env={"COLUMNS": "120"}).output
    assert "Demo 1 (asked)" in table and "Yes" not in table  # asked, never answered


def test_invalid_input_reprompts_and_records_nothing_of_it(tmp_path):
    result, out = _teach(tmp_path, "purple thing\n42\n1 @ 499\n" + DEMOS + "maybe\ny\nq\n")
    assert result.exit_code == 0, result.output
    assert "'purple' is not a value of any attribute" in result.output
    assert "there is no object 42" in result.output
    assert "at 499 cm the small blue rectangle would overhang the table's end" in " ".join(result.output.split())
    assert "Please answer y or n" in result.output
    record = read_session(out)
    answers = record.by_topic("/altl/answer")
    assert [(a["kind"], a["answer"]) for a in answers] == [("label", True), ("quit", True)]  # "maybe" left no trace
    assert len(record.by_topic("/altl/demonstration")) == 2
    assert runner.invoke(app, ["replay", str(out)]).exit_code == 0


def test_explain_shows_the_committee(tmp_path):
    result, _ = _teach(tmp_path, DEMOS + "?\nq\n")
    assert "the robot still has 3 hypotheses" in result.output


def test_undo_takes_back_exactly_the_last_answer_says_which_and_replays(tmp_path):
    # y to the first question and y to "can it go here?", then u at the next question: only the
    # second y goes; the robot gives the first y again itself and asks where again.
    result, out = _teach(tmp_path, DEMOS + "y\ny\nu\nn\nq\n")
    assert result.exit_code == 0, result.output
    record = read_session(out)
    answers = record.by_topic("/altl/answer")
    undo = next(a for a in answers if a["kind"] == "undo")
    where = next(q for q in record.by_topic("/altl/query") if q["kind"] == "location")
    assert undo["took_back"] == f"'yes' to {where['text']}"
    assert f"took back: 'yes' to {where['text']}" in " ".join(result.output.split())
    given = [(a["kind"], a["answer"]) for a in answers if a["kind"] not in ("undo", "quit") and not a.get("repeated")]
    repeated = [(a["kind"], a["answer"]) for a in answers if a.get("repeated")]
    assert [g[1] for g in given] == [True, True, False] and given[1][0] == given[2][0] == "location"
    assert repeated == [given[0]]  # the first answer, given again by the robot, not asked again
    run = _replay_json(out)
    assert run["replay"]["matches"]
    assert run["queries"]["label"] + run["queries"]["feature"] + run["queries"]["location"] == 2


def test_undos_in_a_row_take_back_one_answer_each_back_through_the_iterations(tmp_path):
    # Three answers over two iterations, then three undos: each takes back the answer before the
    # last one taken, also across the start of an iteration.
    result, out = _teach(tmp_path, DEMOS + "y\ny\ny\nu\nu\nu\nq\n")
    assert result.exit_code == 0, result.output
    record = read_session(out)
    asked = [q["text"] for q in record.by_topic("/altl/query") if q["kind"] != "demo"][:3]
    took_back = [a["took_back"] for a in record.by_topic("/altl/answer") if a["kind"] == "undo"]
    assert took_back == [f"'yes' to {text}" for text in reversed(asked)]
    assert "Nothing to take back" not in result.output
    assert _replay_json(out)["replay"]["matches"]


def test_undo_with_nothing_to_take_back_says_so(tmp_path):
    result, out = _teach(tmp_path, DEMOS + "u\nq\n")
    assert result.exit_code == 0, result.output
    assert "Nothing to take back yet." in result.output
    assert runner.invoke(app, ["replay", str(out)]).exit_code == 0


def _kinds(path: Path) -> list[str]:
    return [a["kind"] for a in read_session(path).by_topic("/altl/answer")]


def test_an_undo_that_takes_nothing_back_starts_nothing_again_and_is_recorded_as_empty(tmp_path):
    # u u y u u: two with nothing to take back, the yes, one that takes it back, one with nothing again
    result, out = _teach(tmp_path, DEMOS + "u\nu\ny\nu\nu\nq\n")
    assert result.exit_code == 0, result.output
    assert result.output.count("Nothing to take back yet.") == 3 and result.output.count("took back: 'yes'") == 1
    # the one that took something back is an undo; the others, recorded as what they were, start nothing again
    assert _kinds(out) == ["empty-undo", "empty-undo", "label", "undo", "empty-undo", "quit"]
    queries = [q["kind"] for q in read_session(out).by_topic("/altl/query")]
    assert queries == ["demo", "label", "location", "label"]  # asked again only after the real undo
    run = _replay_json(out)
    assert run["replay"]["matches"]
    notes = " ".join(runner.invoke(app, ["replay", str(out)], env={"COLUMNS": "200"}).output.split())
    assert notes.count("the teacher asked to take an answer back, but there was none") == 3


def test_empty_undo_recorded_keeps_the_earlier_rule_and_replays(tmp_path):
    result, out = _teach(tmp_path, DEMOS + "u\nu\ny\nu\nu\nq\n", "--set", "empty_undo=recorded")
    assert result.exit_code == 0, result.output
    assert _kinds(out).count("undo") == 4  # every u, each one starting its iteration again
    assert _replay_json(out)["replay"]["matches"]


def test_keeping_a_contradicting_demonstration_keeps_it_over_the_earlier_one(tmp_path):
    # The second demonstration's cheese (large red circle) shares no value with the first's (small
    # yellow triangle); "y" keeps the new one, so cheese's hypotheses are the new one's.
    result, out = _teach(tmp_path, "\n" * 5 + "large red circle\n" + "\n" * 2 + "y\n?\nq\n")
    assert result.exit_code == 0, result.output
    text = " ".join(result.output.split())
    assert "kept: rebuilt, dropping 1 earlier demonstration" in text
    assert "For cheese the robot still has 7 hypotheses: color: red; size: large;" in text
    update = next(u for u in read_session(out).by_topic("/altl/update") if u.get("contradiction"))
    assert update["contradiction"].endswith("; rebuilt, dropping 1 earlier demonstration")
    assert _replay_json(out)["replay"]["matches"]


def test_a_session_stops_at_its_last_undo_max_undos_allows_and_replays_so(tmp_path):
    # an undo goes back to an earlier iteration, so a script undoing without end (yes u | altl teach)
    # never reached max_iterations: the session, and its file, grew without limit
    result, out = _teach(tmp_path, DEMOS + "y\n" + "u\n" * 50, "--set", "max_undos=3")
    assert result.exit_code == 0, result.output
    assert ("The session ended after 3 undos, the most one session takes (max_undos; --set max_undos=N allows "
            "more)") in " ".join(result.output.split())
    record = read_session(out)
    # the first u takes the yes back; the next two find nothing to take back, and count all the same
    assert record.complete and _kinds(out)[-3:] == ["undo", "empty-undo", "empty-undo"]
    run = _replay_json(out)
    assert run["replay"]["matches"] and run["stopped_by"] == "max-undos"


def test_contradicting_demonstration_asks_to_keep_or_take_back(tmp_path):
    # The second demonstration's bottom bread shares no value with the first one's: V_1 would be empty.
    contradicting = "\n" * 4 + "small red circle\n" + "\n" * 3
    result, out = _teach(tmp_path, contradicting + "n\n" + "\n" * 4 + "q\n")
    assert result.exit_code == 0, result.output
    text = " ".join(result.output.split())
    assert ("A contradiction: for bread (bottom), this demonstration's small red circle (object 2) conflicts with "
            "the earlier demonstration: no rule fits both.") in text  # the action's label, the object's words
    assert "(unnamed)" not in text and "action 1" not in text
    kinds = [a["kind"] for a in read_session(out).by_topic("/altl/answer")]
    assert kinds[:2] == ["contradiction", "undo"]
    run = _replay_json(out)
    assert run["replay"]["matches"]
    assert run["contradictions"] == []  # taken back: it is not one of the session's contradictions


def test_a_contradiction_takes_y_or_n_and_taking_back_a_demonstration_before_the_questions_says_so(tmp_path):
    # the first two demonstrations as offered; the third's bottom bread (object 2) fits neither earlier one
    result, out = _teach(tmp_path, "\n" * 8 + "2\n3\n2\n1\n" + "u\nn\nq\n", "--demos", "3")
    assert result.exit_code == 0, result.output
    text = " ".join(result.output.split())
    assert "conflicts with the 2 earlier demonstrations: no rule fits them all." in text
    assert "Keep the new one? [y/n/?/q] u Here n takes the new one back. Keep the new one? [y/n/?/q] n" in text
    took_back = "n took back: the demonstration that conflicted with what was shown before; it is asked again "
    assert took_back in text
    again = text.split(took_back)[1]  # the table cleared for it, then the request again
    assert "▼ assembly spot (empty)" in again.split("Please show me the whole task (demonstration 3)")[0]
    assert "Nothing to take back" not in text and "u = undo" not in text.split("A contradiction")[1]
    replayed = runner.invoke(app, ["replay", str(out)], env={"COLUMNS": "200"})
    assert replayed.exit_code == 0, replayed.output
    notes = " ".join(replayed.stdout.split())
    assert ("a contradiction for bread (bottom), taken back before the first question: the teacher took back the "
            "demonstration that conflicted with what was shown before; it is asked again (undo)") in notes
    assert "nothing to take back" not in notes


@pytest.mark.parametrize("width", [60, 80])
def test_what_an_undo_took_back_is_wrapped_between_words_as_the_other_messages_are(tmp_path, width):
    contradicting = "\n" * 4 + "small red circle\n" + "\n" * 3
    result = runner.invoke(app, ["teach", "--out", str(tmp_path / "s.mcap")], input=contradicting + "n\n" + "q\n",
                           env={"COLUMNS": str(width)})
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    start = next(k for k, line in enumerate(lines) if line.startswith("took back:"))
    said = lines[start:start + 3]
    assert all(len(line) <= width for line in said), said
    message = "took back: the demonstration that conflicted with what was shown before; it is asked again"
    assert " ".join(" ".join(said).split()).startswith(message)
    words = set(message.split())
    assert all(set(line.split()) <= words for line in said[:2])  # whole words on every line, none cut in two


def test_existing_session_file_is_never_overwritten(tmp_path):
    out = tmp_path / "s.mcap"
    out.write_bytes(b"precious")
    result = runner.invoke(app, ["teach", "--out", str(out)], input=DEMOS)
    assert result.exit_code == 2 and "exists" in result.output
    assert "Teaching" not in result.output and "recording to" not in result.output  # refused before the banner
    assert out.read_bytes() == b"precious"


def _read_until(proc, marker: str, timeout: float = 30.0) -> str:
    seen = ""
    deadline = time.monotonic() + timeout
    while not seen.endswith(marker):
        if time.monotonic() > deadline:
            raise AssertionError(f"no {marker!r} in {seen[-500:]!r}")
        ch = proc.stdout.read(1)
        if not ch:
            raise AssertionError(f"teach ended early: {seen[-500:]!r}")
        seen += ch
    return seen


def test_teach_killed_with_sigkill_keeps_every_answer(tmp_path):
    out = tmp_path / "killed.mcap"
    env = dict(os.environ, COLUMNS="100", PYTHONUNBUFFERED="1")
    proc = subprocess.Popen([sys.executable, "-m", "altl", "teach", "--out", str(out)], stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    try:
        proc.stdin.write(DEMOS)
        proc.stdin.flush()
        k = 5
        for _ in range(k):
            _read_until(proc, PROMPT)
            proc.stdin.write("y\n")
            proc.stdin.flush()
        _read_until(proc, PROMPT)  # the answer was taken: the next question is on screen
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=10)
    record = read_session(out)
    assert not record.complete
    answered = [a for a in record.by_topic("/altl/answer") if a["kind"] != "demo"]
    assert len(answered) == k
    result = runner.invoke(app, ["replay", str(out), "--json"])
    assert result.exit_code == 0, result.output
    run = json.loads(result.stdout)
    assert run["replay"]["matches"] and not run["replay"]["complete"]
    assert run["queries"]["total"] - run["queries"]["demo"] == k
    fixed = tmp_path / "fixed.mcap"
    assert runner.invoke(app, ["recover", str(out), str(fixed)]).exit_code == 0
    recovered = read_session(fixed)  # finished now, and still saying it holds only part of a session
    assert not recovered.complete and "recovered (altl recover) from" in recovered.end_note
    assert runner.invoke(app, ["replay", str(fixed)]).exit_code == 0


def test_ctrl_c_finishes_the_session_file(tmp_path):
    out = tmp_path / "interrupted.mcap"
    env = dict(os.environ, COLUMNS="100", PYTHONUNBUFFERED="1")
    proc = subprocess.Popen([sys.executable, "-m", "altl", "teach", "--out", str(out)], stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    proc.stdin.write(DEMOS + "y\n")
    proc.stdin.flush()
    _read_until(proc, PROMPT)  # demonstrations taken
    _read_until(proc, PROMPT)  # the first answer taken: the second question is waiting
    proc.send_signal(signal.SIGINT)
    rest, _ = proc.communicate(timeout=20)
    assert proc.returncode == 130 and "saved" in rest
    record = read_session(out)
    assert record.complete
    assert [a["kind"] for a in record.by_topic("/altl/answer")] == ["label"] or \
        [a["kind"] for a in record.by_topic("/altl/answer")] == ["feature"]
    assert runner.invoke(app, ["replay", str(out)]).exit_code == 0


def test_the_summary_gives_the_absolute_path_and_the_number_of_questions(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    result = runner.invoke(app, ["teach"], input=DEMOS + "y\n" * 40, env={"COLUMNS": "100"})
    assert result.exit_code == 0, result.output
    (saved,) = (tmp_path / "sessions").glob("*.mcap")
    text = " ".join(result.output.split())
    assert f"Saved to {saved}" in text and saved.is_absolute()
    queries = read_session(saved).by_topic("/altl/query")  # a demonstration asked for counts as one
    assert f"after {len(queries)} questions answered." in text
    assert "Every place it tried was accepted at least once. No more questions." in text


def test_the_summary_says_when_every_place_was_rejected(tmp_path):
    result, out = _teach(tmp_path, DEMOS + "n\n" * 80)
    assert result.exit_code == 0, result.output
    text = " ".join(result.output.split())
    assert ("Every place it tried for bread (bottom), cheese, meat, bread (top) was rejected: there it "
            "knows only the places of your demonstrations.") in text
    assert "No more questions" not in text and "learned every action" not in text


def test_the_summary_after_a_quit_claims_neither_certainty_nor_the_end_of_questions(tmp_path):
    # The learner that weighs answers always has a best guess; a quit early leaves it far from sure.
    result, _ = _teach(tmp_path, "\n" * 6 + "y\n" * 8 + "q\n", "coffee", "--teacher-error", "0.1")
    assert result.exit_code == 0, result.output
    text = " ".join(result.output.split())
    assert "Session ended by the teacher" in text and "It has a best guess of which objects every action takes." in text
    assert "It is sure which" not in text and "No more questions" not in text
    assert "It is only " in text and "sure of what it learned, below the 96.5% it aims for." in text


def test_replay_piped_at_80_columns_shows_placements_undos_and_contradictions(tmp_path):
    # A contradicting second demonstration kept (y), one answer given and taken back (u), one more.
    contradicting = "\n" * 4 + "small red circle\n" + "\n" * 3
    result, out = _teach(tmp_path, contradicting + "y\ny\nu\nn\nq\n")
    assert result.exit_code == 0, result.output
    shown = runner.invoke(app, ["replay", str(out)], env={"COLUMNS": "80"})
    assert shown.exit_code == 0, shown.output
    text = " ".join(shown.stdout.split())
    assert "Placed" in shown.stdout
    # each note names the table row of its iteration: the demonstration asked for, then the first question
    assert "Demo 2: a contradiction for bread (bottom), kept (the robot rebuilt that action)" in text
    # the answer it took back, by its words: four undos in a row are four lines that differ
    assert "AL 1: the teacher took back 'yes' to Does the shape (circle) matter for bread (bottom)? (undo)" in text
    assert ("contradiction kept: action 1: this demonstration's small red circle (object 2) conflicts with the "
            "earlier demonstration") in text


def test_replay_piped_at_80_columns_shows_every_location_answer():
    shown = runner.invoke(app, ["replay", "sessions/paper-sandwich.mcap"], env={"COLUMNS": "80"})
    assert shown.exit_code == 0, shown.output
    assert all(len(line) <= 80 for line in shown.stdout.splitlines())
    record = read_session("sessions/paper-sandwich.mcap")
    located = [a for a in record.by_topic("/altl/answer") if a["kind"] == "location"]
    cells = [c for c in shown.stdout.split("│") if c.strip().startswith(("yes (", "no ("))]
    assert len(cells) == len(located) == 7
    assert [c.strip().startswith("yes") for c in cells] == [a["answer"] for a in located]


def _one_action_task(folder: Path, name: str, attributes: str, criteria: str, rest: str) -> Path:
    """A task of one action over two attributes, each of whose values has an 8 × 3 cm tile."""
    first, values = attributes.split(": [", 1)[0].strip("{ "), attributes.split("[", 1)[1].split("]")[0]
    tiles = ", ".join(f"{v.strip()}: {{width: 8, thickness: 3}}" for v in values.split(","))
    (folder / "d.yaml").write_text(f"name: {name}\nattributes: {attributes}\ntiles: {{by: {first}, {tiles}}}\n"
                                   "table: {surface: 21}\n")
    (folder / "t.yaml").write_text(f"name: {name}\ndomain: d.yaml\nactions:\n  - {{label: one, criteria: {criteria}, "
                                   f"expectations: {{mean: [0.0, 22.5], std: [5.0, 2.0]}}}}\n{rest}")
    return folder / "t.yaml"


def test_a_task_file_step_whose_words_alone_are_ambiguous_is_offered_and_taken(tmp_path):
    # "red" is a colour and a shade: the demonstration's object "red dark" is offered and Enter takes it
    _one_action_task(tmp_path, "one-red", "{colour: [red, blue], shade: [red, dark]}", "{colour: red}",
                     "demonstrations:\n  - [{colour: red, shade: dark}]\n"
                     "scenes:\n  s: [{id: 1, colour: red, shade: red}, {id: 2, object: blue dark}]\n")
    out = tmp_path / "s.mcap"
    result = runner.invoke(app, ["teach", str(tmp_path / "t.yaml"), "--out", str(out)], input="\nq\n",
                           env={"COLUMNS": "100"})
    assert result.exit_code == 0, result.output
    assert "Teaching one-red — 1 action," in result.output and "[red dark (new)]" in result.output
    steps = read_session(out).by_topic("/altl/demonstration")[0]["steps"]
    assert steps[0]["object"]["values"] == {"colour": "red", "shade": "dark"}
    assert runner.invoke(app, ["replay", str(out)]).exit_code == 0


def test_a_refused_step_is_answered_with_examples_that_read_back(tmp_path):
    # Both attributes have the values x and y: "x y" names no one object, so it is no example to give
    _one_action_task(tmp_path, "xy", "{top: [x, y], bottom: [x, y]}", "{top: x}",
                     "scenes:\n  s: [{id: 1, top: x, bottom: y}, {id: 2, top: y, bottom: x}]\n")
    result = runner.invoke(app, ["teach", str(tmp_path / "t.yaml"), "--out", str(tmp_path / "s.mcap")],
                           input="x y\n?\nq\n", env={"COLUMNS": "200"})
    assert result.exit_code == 0, result.output
    said = " ".join(result.output.split())
    assert "'x' is ambiguous" in said and "Try e.g. '1' or '1 @ 1.5'." in said
    assert "its description (its values, in any order and capitals)" in said and "e.g. x y" not in said
    assert "the whole tile must lie on the table, which ends 500 cm either side" in said  # anywhere on the table


def test_quitting_before_the_demonstrations_asked_for_are_given_replays_with_a_table(tmp_path):
    result, out = _teach(tmp_path, "q\n", "--demos", "3")
    assert result.exit_code == 0, result.output
    replayed = runner.invoke(app, ["replay", str(out)], env={"COLUMNS": "100"})
    assert replayed.exit_code == 0, replayed.output
    assert "Demo 1" not in replayed.output and "the teacher ended the session (quit)" in replayed.output


@pytest.mark.parametrize("typed", ["\n\n\n\nq\n", "\n\n\n\n\n\nq\n", "\n\n\n\n\n"])
def test_only_the_demonstrations_given_have_rows_and_count(tmp_path, typed):
    # One demonstration whole, then the teacher quits (or input ends) during the second: no row for it.
    result, out = _teach(tmp_path, typed, "--demos", "2")
    assert result.exit_code == 0, result.output
    replayed = runner.invoke(app, ["replay", str(out)], env={"COLUMNS": "100"})
    assert replayed.exit_code == 0, replayed.output
    assert "Demo 1" in replayed.output and "Demo 2" not in replayed.output
    run = _replay_json(out)
    assert run["demos"] == 1 and len(run["version_space"]) == 1
    assert len(read_session(out).by_topic("/altl/demonstration")) == 1


def test_a_percentage_keeps_the_decimal_that_tells_it_from_its_neighbour():
    from altl.cli.output import percent

    assert (percent(0.965), percent(0.97), percent(0.5), percent(0.9712)) == ("96.5%", "97%", "50%", "97.1%")
    # short of certainty it never reads 100 %
    assert (percent(0.996), percent(0.9996), percent(1.0)) == ("99.6%", "> 99.9%", "100%")


# The sandwich's ground truth, written out here: each action's criteria as (attribute, value) pairs.
_SANDWICH = {"bread (bottom)": {("shape", "rectangle")}, "cheese": {("color", "yellow"), ("size", "small")},
             "meat": {("color", "red"), ("shape", "circle")}, "bread (top)": {("shape", "rectangle")}}


def _truthful(question: str) -> str:
    """What a person who knows the sandwich answers ("y" to any place: every place asked is near)."""
    import re

    feature = re.search(r"Does the (\w+) \((\w+)\) matter for (.+?)\? \[", question)
    if feature:
        return "y" if (feature[1], feature[2]) in _SANDWICH[feature[3]] else "n"
    label = re.search(r"Can I use object \d+ \((.+?)\) for (.+?)\? \[", question)
    if label:
        size, color, shape = label[1].split()
        values = {("size", size), ("color", color), ("shape", shape)}
        return "y" if _SANDWICH[label[2]] <= values else "n"
    return "y"


def test_the_summary_says_whether_what_was_learned_is_the_task_files(tmp_path):
    # A person who answers every question truthfully, reading each question as it comes (stdin a pipe).
    process = subprocess.Popen([sys.executable, "-m", "altl", "teach", "--out", str(tmp_path / "t.mcap")],
                               stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True,
                               bufsize=1,
                               env={**os.environ, "COLUMNS": "400"}, cwd=tmp_path)
    assert process.stdin is not None and process.stdout is not None
    process.stdin.write("\n" * 8)  # the task file's two demonstrations, step by step
    process.stdin.flush()
    said = ""
    while chunk := os.read(process.stdout.fileno(), 65536).decode():  # a prompt ends without a newline
        said += chunk
        if said.rstrip().endswith("[y/n/?/u/q]"):
            process.stdin.write(_truthful(said.rstrip().rpartition("\n")[2]) + "\n")
            process.stdin.flush()
    assert process.wait(timeout=60) == 0
    text = " ".join(said.split())
    assert "These are the task file's criteria for every action." in text and "says otherwise" not in text
    # "no" to "Does the shape (circle) matter for meat?": it learns meat by its colour alone, and says so
    wrong, out = _teach(tmp_path, "\n" * 8 + "y\nn\nu\ny\nn\ny\nn\ny\nn\ny\ny\n")
    assert wrong.exit_code == 0, wrong.output
    text = " ".join(wrong.output.split())
    assert "The task file says otherwise for meat: color: red, shape: circle (learned: color: red)." in text
    assert _replay_json(out)["correct"] is False


def test_a_person_can_be_asked_by_any_strategy_and_the_session_says_which(tmp_path):
    result, out = _teach(tmp_path, DEMOS + "y\n" * 30, "--strategy", "feature-only", "--teacher-id", "P07")
    assert result.exit_code == 0, result.output
    assert read_session(out).session["strategy"] == "feature-only"
    asked = [q["kind"] for q in read_session(out).by_topic("/altl/query")]
    assert "feature" in asked and "label" not in asked  # feature questions only (with their places, and the demo)
    shown = runner.invoke(app, ["replay", str(out)], env={"COLUMNS": "200"})
    assert shown.exit_code == 0, shown.output
    title = " ".join(shown.stdout.split("┏")[0].split())  # above the table, wrapped to its width
    assert "feature-only" in title and "taught at the terminal by P07" in title and "trial" not in title
    unknown = runner.invoke(app, ["teach", "--strategy", "nope"], input="")
    assert unknown.exit_code == 2 and "Teaching" not in unknown.output


def test_a_demonstration_the_task_file_has_none_for_offers_nothing_and_says_so(tmp_path):
    result, _ = _teach(tmp_path, DEMOS + "q\n", "--strategy", "passive")  # passive asks for a third
    assert result.exit_code == 0, result.output
    first, third = (" ".join(part.split()) for part in result.output.split("(demonstration ")[1:4:2])
    assert first.startswith("1)") and "Enter takes the offered object" in first
    assert third.startswith("3)") and "Enter takes" not in third.split("1/4")[0]
    assert "The task file has no demonstration of its own to offer for this one" in third



def test_help_at_a_step_that_offers_nothing_does_not_speak_of_an_offer(tmp_path):
    result, _ = _teach(tmp_path, DEMOS + "?\nq\n", "--strategy", "passive")  # the third offers nothing
    assert result.exit_code == 0, result.output
    first, third = (" ".join(part.split()) for part in result.output.split("(demonstration ")[1:4:2])
    (tmp_path / "first").mkdir()
    offered, asked = _teach(tmp_path / "first", "?\nq\n")[0], third.split("1/4", 1)[1]  # the first offers one
    assert "Enter takes the offered object in brackets;" in " ".join(offered.output.split())
    assert "A step names the object" in asked and "Enter takes" not in asked


def test_a_line_that_is_not_utf8_is_named_by_its_bytes_and_asked_again(tmp_path):
    # bytes straight from the terminal or a script, through a real process's stdin, strict decoding too
    out = tmp_path / "u.mcap"
    answers = b"\xff\xfe\n" + b"gr\xfcn\n" + DEMOS.encode() + b"y\n" + b"\xff\n" + b"q\n"
    for strict in ({}, {"PYTHONIOENCODING": "utf-8:strict"}):
        out.unlink(missing_ok=True)
        done = subprocess.run([sys.executable, "-m", "altl", "teach", "--out", str(out)], input=answers,
                              capture_output=True, env={**os.environ, "COLUMNS": "100", **strict}, timeout=120)
        said = done.stdout.decode("utf-8", errors="strict")  # altl writes only UTF-8 itself
        assert done.returncode == 0, done.stderr
        assert said.count("That is not UTF-8 text (byte 0xff); please type it again.") == 2  # a step, a y/n
        assert "That is not UTF-8 text (byte 0xfc); please type it again." in said
        assert "\\udc" not in said and "not a value of any attribute" not in said
        answered = [a for a in read_session(out).by_topic("/altl/answer") if a["kind"] != "quit"]
        assert len(answered) == 1 and answered[0]["answer"] is True  # the bad line was no answer


def test_enter_takes_the_offer_when_several_parked_objects_fit_it(tmp_path):
    # Two parked objects alike: the task file's step names either, so Enter takes the first, by its id
    (tmp_path / "d.yaml").write_text("name: one\nattributes: {color: [red, blue]}\n"
                                     "tiles: {by: color, red: {width: 4, thickness: 1},"
                                     " blue: {width: 4, thickness: 1}}\n"
                                     "table: {surface: 0}\n")
    (tmp_path / "t.yaml").write_text("name: t\ndomain: d.yaml\nactions:\n- label: first\n  criteria: {color: red}\n"
                                     "  expectations: {mean: [0, 1], std: [1, 0.5]}\n"
                                     "demonstrations:\n- [{color: red, at: [0, 1]}]\n- [{color: red, at: [0.5, 1]}]\n"
                                     "scenes:\n  s: [{id: 1, color: red}, {id: 2, color: red}, {id: 3, color: blue}]\n")
    out = tmp_path / "s.mcap"
    result = runner.invoke(app, ["teach", str(tmp_path / "t.yaml"), "--scene", "s", "--out", str(out)],
                           input="\n\nq\n", env={"COLUMNS": "100"})
    assert result.exit_code == 0, result.output
    assert "1/1 first [1 red @ 0]:" in result.output and "both fit that description" not in result.output
    assert "your demonstration, bottom first: 1 red" in result.output


def test_a_session_quit_before_any_example_says_so_rather_than_not_yet_sure(tmp_path):
    result, _ = _teach(tmp_path, "\nq\n")  # one step of the first demonstration, then quit: no example
    assert result.exit_code == 0, result.output
    text = " ".join(result.output.split())
    assert "It has seen no example yet of: bread (bottom), cheese, meat, bread (top)." in text
    assert "not yet sure" not in text


def test_a_session_quit_midway_through_a_demonstration_says_its_steps_are_not_kept(tmp_path):
    result, out = _teach(tmp_path, "\n" * 4 + "\n" + "q\n")  # the first demonstration, one step of the second
    assert result.exit_code == 0, result.output
    text = " ".join(result.output.split())
    assert "The demonstration under way, 1 of 4 steps, is not kept: a demonstration is recorded whole." in text
    finished, _ = _teach(tmp_path / "whole", DEMOS + "q\n")
    assert "demonstration under way" not in finished.output  # quit at a question: nothing was left midway


def test_ctrl_c_midway_through_a_demonstration_says_its_steps_are_not_kept(tmp_path):
    out = tmp_path / "s.mcap"
    process = subprocess.Popen([sys.executable, "-m", "altl", "teach", "--out", str(out)], stdin=subprocess.PIPE,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               cwd=Path(__file__).resolve().parents[2])
    process.stdin.write("4\n3\n")  # two steps of the first demonstration; it waits for the third
    process.stdin.flush()
    time.sleep(3)
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 130, err
    assert (f"interrupted; the session so far is saved in {out} (the demonstration under way, 2 of 4 steps, is "
            "not kept: a demonstration is recorded whole)") in " ".join(err.split())


def test_an_answer_typed_at_a_demonstration_step_says_it_is_a_step(tmp_path):
    result, _ = _teach(tmp_path, "\n" * 4 + "y\n" + "q\n")  # 'y' at the first step of the second demonstration
    assert result.exit_code == 0, result.output
    assert ("This is a step of a demonstration, not a question: name the object you put down (Enter takes the "
            "offered one), or ? for help.") in " ".join(result.output.split())
    assert "'y' is not a value of any attribute" not in result.output


def test_a_value_spelled_like_an_answer_is_still_a_step(tmp_path):
    # attributes and values are data: in a domain with the value 'no', 'no' at a step is that object
    (tmp_path / "d.yaml").write_text(
        "name: d\nattributes: {fragile: [yes, no], size: [small, large]}\n"
        "tiles: {by: size, small: {width: 4, thickness: 1}, large: {width: 8, thickness: 1}}\ntable: {surface: 0}\n")
    (tmp_path / "t.yaml").write_text(
        "name: t\ndomain: d.yaml\nactions:\n- label: first\n  criteria: {size: large}\n"
        "  expectations: {mean: [0, 1], std: [1, 0.5]}\n"
        "scenes:\n  s: [{id: 1, fragile: 'no', size: large}, {id: 2, fragile: 'yes', size: small}]\n")
    result = runner.invoke(app, ["teach", str(tmp_path / "t.yaml"), "--scene", "s", "--out", str(tmp_path / "s.mcap")],
                           input="no\nq\n", env={"COLUMNS": "100"})
    assert result.exit_code == 0, result.output
    assert "your demonstration, bottom first: 1 no large" in result.output or "1 large no" in result.output, \
        result.output
    assert "This is a step of a demonstration" not in result.output


def test_replay_ends_with_what_the_session_learned_otherwise_than_the_task_file(tmp_path):
    # yes to everything: the robot learns two actions more generally than the task file has them
    result, out = _teach(tmp_path, DEMOS + "y\n" * 40)
    assert result.exit_code == 0, result.output
    replayed = runner.invoke(app, ["replay", str(out)], env={"COLUMNS": "200"})
    assert replayed.exit_code == 0, replayed.output
    assert ("learned otherwise than the task file: cheese: size: small (the task file: color: yellow, size: small); "
            "meat: shape: circle (the task file: color: red, shape: circle)") in " ".join(replayed.stdout.split())
    paper = runner.invoke(app, ["replay", str(Path(__file__).parents[2] / "sessions" / "paper-sandwich.mcap")])
    assert paper.exit_code == 0 and "learned otherwise" not in paper.stdout and "not learned" not in paper.stdout
    quit_early = tmp_path / "q"
    quit_early.mkdir()
    _, early = _teach(quit_early, DEMOS + "q\n")
    said = runner.invoke(app, ["replay", str(early)], env={"COLUMNS": "200"}).stdout
    assert "not learned yet: bread (bottom), cheese, meat, bread (top)" in said


def test_blind_keeps_the_task_file_s_criteria_from_the_end_screen(tmp_path):
    # yes to everything learns cheese and meat more generally than the task file: said, unless blind
    seen, _ = _teach(tmp_path, DEMOS + "y\n" * 40)
    assert "The task file says otherwise for cheese: color: yellow, size: small" in " ".join(seen.output.split())
    (tmp_path / "b").mkdir()
    blind, out = _teach(tmp_path / "b", DEMOS + "y\n" * 40, "--blind")
    assert blind.exit_code == 0, blind.output
    end = " ".join(blind.output.split()).split("What the robot learned")[1]
    assert "task file" not in end and "yellow" not in end and "It is sure which objects every action takes." in end
    assert _replay_json(out)["correct"] is False  # the file says it all the same


def test_question_mark_at_a_question_asked_again_says_why_the_robot_asks_again(tmp_path):
    # a robot that assumes a teacher error asks doubtful questions again; ? before every answer
    result, _ = _teach(tmp_path, DEMOS + "?\ny\n" * 60, "--teacher-error", "0.1")
    assert result.exit_code == 0, result.output
    text = " ".join(result.output.split())
    why = "It asks a question again because it allows that an answer can be a slip"
    first_again = text.index("I am asking this again")
    assert why not in text[:first_again] and why in text[first_again:]
    assert text.count(why) == text.count("I am asking this again")  # each asked again explains it, and no other

"""``altl replay`` and ``altl recover``: look at a recorded session again, mend a cut-off one."""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from altl.cli.output import counted, err, fail, out, say
from altl.core.text import QUIT_SHOWN, one_line
from altl.errors import AltlError, InputError

if TYPE_CHECKING:
    from altl.files.sessionfile import SessionRecord


def replay(
    session_file: Annotated[Path, typer.Argument(metavar="SESSION.mcap", help="A recorded session file.")],
    json_out: Annotated[bool, typer.Option("--json", metavar="",
                                           help="Write the session as an evaluate run (JSON) to stdout.")]
    = False,
    step: Annotated[bool, typer.Option("--step", metavar="", help="Walk through the session one row at a time.")]
    = False,
) -> None:
    """Replay a recorded session: rebuild the learner, feed it the recorded demonstrations and answers,
    print its Table II, and check that every query and update is the recorded one (exit 1 if not).
    """
    try:
        _replay(session_file, json_out, step)
    except AltlError as e:
        fail(e)


def _replay(path: Path, json_out: bool, step: bool) -> None:
    from altl.cli.stepping import walk
    from altl.cli.table_two import table_two
    from altl.cli.terminal import TerminalTeacher
    from altl.sessions.replay import check, recorded_run
    from altl.sessions.replay import replay as run_replay

    if step and json_out:
        raise InputError("--json writes the whole session at once, so there is nothing to step through: give one "
                         "of the two", field="--step")
    report = run_replay(path)
    run = recorded_run(report)  # who taught and the session's own time, as the file records them
    run["session_file"] = str(path)
    messages = err()
    if json_out:
        run["replay"] = {"matches": report.ok, "compared": report.compared, "divergence": report.divergence,
                         "complete": report.record.complete, "end_note": report.record.end_note,
                         "seconds": report.result.seconds, "physics_seconds": report.result.physics_seconds}
        sys.stdout.write(json.dumps(run, indent=1) + "\n")
    else:
        console = out()
        # what the file records is shown as one line (a file from elsewhere may hold an escape sequence)
        who = one_line(str(run["teacher_id"])) if run["teacher_id"] else ""
        taught = (f"taught at the terminal{' by ' + who if who else ''}"
                  if run["teacher"] == TerminalTeacher.kind else f"trial {run['trial']}")  # a person's has none
        task, strategy, scene = (one_line(str(run[key])) for key in ("task", "strategy", "scene"))
        title = f"{path} — {task}, {strategy}, scene {scene}, seed {run['seed']}, {taught}"
        notes = answer_notes(report.record, run)
        if step and sys.stdin is not None and sys.stdin.isatty():
            walk(run, title, notes)
        else:  # --step without a terminal to step in: the whole table at once
            console.print(table_two(run, title=title, notes=[text for _, text in notes]))
    for note in report.notes:
        say(messages, "yellow", f"note: {note}")
    check(report)
    say(messages, "green", f"replay matches the record ({counted(report.compared, 'message')} compared)")


def answer_notes(record: SessionRecord, run: dict[str, Any]) -> list[tuple[float, str]]:
    """The undos, quits and contradictions of a session, and a stop by a signal, one line each with the
    table row of its iteration (Table II has no row for them: an undone answer is gone, and a
    contradiction is not a query), as ``(iteration, line)``; what is told of the whole session
    comes last, at an infinite iteration."""
    from altl.cli.table_two import row_labels
    from altl.sessions.state import DEMONSTRATION_TAKEN_BACK

    labels = [a["label"] for a in record.session["task"]["actions"]]
    rows = list(zip((e["iteration"] for e in run["trace"]), row_labels(run), strict=True))

    def at(iteration: int) -> str:
        """The row of ``iteration``; an iteration left without one is named by the row before it."""
        same = [name for i, name in rows if i == iteration]
        before = [name for i, name in rows if i < iteration]
        return same[0] if same else f"after {before[-1]}" if before else "before the first question"

    notes: list[tuple[float, str]] = []
    answers = record.by_topic("/altl/answer")
    for before, a in zip([None, *answers], answers, strict=False):
        refused = before is not None and before["kind"] == "contradiction" and not before["answer"]
        if a["kind"] == "undo":  # what it took back, where the file can say (its schema has took_back)
            # a demonstration given before the questions is taken back without words in the file
            took = a.get("took_back") or (DEMONSTRATION_TAKEN_BACK if refused else None)
            what = (f"took back {took}" if took else "took the last answer back"
                    if "took_back" not in record.fields.get("/altl/answer", ()) else "had nothing to take back")
            said = f"the teacher {what} (undo)"
        elif a["kind"] == "empty-undo":
            said = "the teacher asked to take an answer back, but there was none"
        elif a["kind"] == "quit":  # a plug-in's words, kept whole in the file
            said = f"the teacher ended the session ({one_line(str(a.get('reason') or 'quit'), QUIT_SHOWN)})"
        elif a["kind"] == "contradiction":
            action = a.get("action")
            what = labels[action] if action is not None and 0 <= action < len(labels) else "an action"
            said = (f"a contradiction for {what}, "
                    f"{'kept (the robot rebuilt that action)' if a['answer'] else 'taken back'}")
        else:
            continue
        notes.append((a["iteration"], f"{at(a['iteration'])}: {said}"))
    if record.stopped:  # after the last row: the stop came before the next answer
        last = max((e["iteration"] for e in run["trace"]), default=0)
        how = "ended by an error" if record.stopped_by == "error" else "stopped"
        notes.append((last + 1, f"{at(last + 1)}: the session was {how}: {one_line(str(record.stopped))}; "
                      "nothing after it was recorded"))
    notes += [(math.inf, f"contradiction kept: {c}") for c in run.get("contradictions", [])]
    return notes + [(math.inf, line) for line in _learned_notes(record, run)]


def _learned_notes(record: SessionRecord, run: dict[str, Any]) -> list[str]:
    """What the session ended knowing, where that is not the task file's criteria (which the table's
    rows do not show): the actions learned otherwise, and those not yet learned."""
    def words(criteria: dict[str, str]) -> str:
        return one_line(", ".join(f"{a}: {v}" for a, v in criteria.items()) or "anything", QUIT_SHOWN)

    differ, open_ = [], []
    for action, learned in zip(record.session["task"]["actions"], run.get("learned") or (), strict=False):
        label = one_line(str(action["label"]), QUIT_SHOWN)
        if learned["criteria"] is None:
            open_.append(label)
        elif learned["criteria"] != action["criteria"]:
            differ.append(f"{label}: {words(learned['criteria'])} (the task file: {words(action['criteria'])})")
    return ([f"learned otherwise than the task file: {'; '.join(differ)}"] * bool(differ)
            + [f"not learned yet: {', '.join(open_)}"] * bool(open_))


def recover(
    broken: Annotated[Path, typer.Argument(metavar="BROKEN.mcap", help="A session file cut off or damaged.")],
    fixed: Annotated[Path, typer.Argument(metavar="FIXED.mcap", help="Where to write the repaired file (new).")],
) -> None:
    """Rewrite every readable record of a cut-off or damaged session file into a valid MCAP file,
    marked as recovered from a file read in part (replay and export go on saying so).
    """
    from altl.cli.writable import not_stdout
    from altl.files.sessionfile import read_session
    from altl.files.sessionfile import recover as do_recover

    try:
        not_stdout(fixed, "FIXED.mcap", "the recovered session cannot be stdout ('-'): it is a file to replay")
        record = read_session(broken)
        n = do_recover(broken, fixed)
    except AltlError as e:
        fail(e)
    say(err(), "", f"{broken}: {record.end_note}")
    marked = "" if record.complete else ", marked as recovered from a file read in part"
    say(out(), "", f"wrote {counted(n, 'message')} to {fixed}{marked}")

"""``altl teach``: a person teaches the robot in the terminal; the session is recorded as it goes."""

from __future__ import annotations

import io
import os
import signal
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from altl.cli.arguments import (
    SetOption,
    count_option,
    file_option,
    parse_sets,
    parse_teacher_errors,
    seed_option,
    teacher_error_option,
)
from altl.cli.output import counted, err, fail, out, say, tell
from altl.cli.writable import not_stdout
from altl.core.limits import MAX_DEMOS
from altl.core.stops import STOPPING, Stopped, catching_stops, raise_stopped, stop_reason
from altl.core.text import has_control
from altl.core.validation import shown
from altl.errors import AltlError, InputError

if TYPE_CHECKING:
    from altl.cli.terminal import TerminalTeacher


_STOPS = (signal.SIGINT, *STOPPING)


def _stop(signum: int, frame: object) -> None:
    _ignore_stops()  # the first stop is the one: a second Ctrl-C must not cut the file's finishing short
    raise_stopped(signum, frame)


def _ignore_stops() -> None:
    for s in _STOPS:
        signal.signal(s, signal.SIG_IGN)


def teach(
    task: Annotated[str | None, typer.Argument(help="Task file or bundled task name (default: sandwich).")] = None,
    scene: Annotated[
        str | None, typer.Option(help="A scene named in the task file, or 'random'. Default: the first scene.")
    ] = None,
    demos: Annotated[int, count_option(0, MAX_DEMOS, "Demonstrations you give before the robot asks.")] = 1,
    seed: Annotated[int, seed_option("Seed of the robot's random choices (tie-breaks, query points).")] = 0,
    out_file: Annotated[
        Path | None, file_option("--out", "Session file to write, never overwritten. Default: a new file in "
                                 "sessions/, named by the time and the task.")
    ] = None,
    teacher_error: Annotated[
        str | None, teacher_error_option("One value, the rate the robot thinks you err at. Default: "
                                         "the task's option (0).")
    ] = None,
    teacher_id: Annotated[
        str | None, typer.Option(help="Who teaches, for a study (e.g. P07): recorded in the session, and a "
                                 "column of altl export. Default: none recorded.")
    ] = None,
    strategy: Annotated[
        str, typer.Option(help="How the robot picks its questions: {strategies}; recorded in "
                          "the session.")
    ] = "paper",
    blind: Annotated[
        bool, typer.Option("--blind", help="Do not say at the end whether the robot learned the task file's "
                           "criteria, nor what they are: a study participant must not see the answer key.")
    ] = False,
    sets: SetOption = None,
) -> None:
    """Teach the robot a task by answering its questions in the terminal; the session is recorded.

    Answer y or n; ? explains the question, u undoes the last answer, q ends the session (it is
    saved). A demonstration step is a scene id (3) or a description (large green rectangle, in the
    bundled tasks' blocks),
    optionally with '@ X' for the x offset in cm. Without a terminal the same lines are read from
    stdin: altl teach < answers.txt.
    """
    try:
        _teach(task, scene, demos, seed, out_file, sets, teacher_error, teacher_id, strategy, blind)
    except AltlError as e:
        fail(e)


def _teach(task_name: str | None, scene: str | None, demos: int, seed: int, out_file: Path | None,
           sets: list[str] | None, teacher_error: str | None = None, teacher_id: str | None = None,
           strategy: str = "paper", blind: bool = False) -> None:
    from rich.markup import escape

    from altl.cli.ending import summary_lines
    from altl.cli.render import draw_table, learned_table
    from altl.cli.terminal import TerminalTeacher
    from altl.cli.typed import HELP
    from altl.core.options import task_options
    from altl.core.rngs import make_rngs
    from altl.files.recording import default_session_path, recorded_session
    from altl.files.sourcemarks import locate_in
    from altl.files.taskfile import load_task, resolve_task
    from altl.learning.strategies import get_strategy
    from altl.sessions.events import AnswerGiven, DemonstrationAsked, ModelUpdated, NothingTakenBack, Undone
    from altl.sessions.loop import Session
    from altl.sessions.runs import SessionConfig
    from altl.sessions.state import DEMONSTRATION_TAKEN_BACK
    from altl.sessions.wire import EventRecorder
    from altl.teachers.wording import demonstration_reason
    from altl.world.checks import scene_problem
    from altl.world.scenes import default_scene, scene_objects
    from altl.world.table import Table

    not_stdout(out_file, "--out", "the session file cannot be stdout ('-'), where the robot talks to you")
    task_path = resolve_task(task_name)
    task = load_task(task_path)
    overrides = parse_sets(sets)
    if teacher_error is not None:
        errors = parse_teacher_errors(teacher_error, overrides)
        if len(errors) > 1:
            raise InputError("teach takes one error rate (evaluate compares several)", field="--teacher-error")
        overrides["teacher_error"] = errors[0]
    options = task_options(task, overrides)
    rngs = make_rngs(seed)
    scene_name, objects = scene_objects(task, scene or default_scene(task), rngs.scene, options.scene_objects)
    problem = scene_problem(task, scene_name)
    if problem is not None:  # the file's scene is too wide to park: said at its line, as validate says it
        raise locate_in(task_path, problem)
    get_strategy(strategy)  # an unknown name is refused before anything is shown
    config = SessionConfig(task, scene_name, objects, options, strategy=strategy, seed=seed, demos=demos)
    try:
        path = (out_file or default_session_path(task.name)).resolve()
    except RuntimeError:  # a loop of symbolic links (an OSError from Python 3.13, said as the others are)
        raise InputError(f"{str(out_file)!r} is a loop of symbolic links; give a file name", field="--out") from None
    if sys.stdin is None:  # started with stdin closed (<&-): no answers will come, end at once
        sys.stdin = open(os.devnull)  # noqa: SIM115 - stays open for the life of the process
    if isinstance(sys.stdin, io.TextIOWrapper):  # bytes that are not UTF-8 reach the prompt, which names them
        sys.stdin.reconfigure(errors="surrogateescape")
    console = out()
    interactive = sys.stdin.isatty()
    if teacher_id is not None and not teacher_id.strip():
        raise InputError("must not be empty", field="--teacher-id")
    if teacher_id is not None and has_control(teacher_id):  # it is shown by replay and in the tables of export
        raise InputError(f"must not hold a control character (a newline, a tab, an escape) or a byte that is not "
                         f"UTF-8, got {shown(teacher_id)}", field="--teacher-id")
    teacher = TerminalTeacher(task, objects, console, echo=not interactive,  # a script's answers take no time
                              clock=time.monotonic if interactive else None,
                              teacher_id=teacher_id.strip() if teacher_id else None)
    parked = Table(task.domain, objects).parked  # a scene too wide to park is an error before anything is shown
    recording = False  # whether the file is this session's (an existing one is refused, and is not)
    try:
        with catching_stops(_STOPS, _stop), recorded_session(path) as emit:  # an existing file: refused at once
            recording = True
            console.print(escape(f"Teaching {task.name} — {counted(len(task.actions), 'action')}, bottom of the "
                                 "stack first: " + ", ".join(a.label for a in task.actions)), style="bold",
                          highlight=False)
            solvable = ("solvable_scenes is on: the robot assumes every step can use some object on this table; if "
                        "none can, it reports a contradiction." if options.solvable_scenes else "")
            where = f"recording to {path}"
            # on a terminal the drawing leaves room for what follows it, down to the first step's prompt
            then = [HELP, escape(solvable), escape(where)] + ([teacher.intro(0), teacher.step_prompt(0, 0)]
                                                                  if demos else [])
            console.print(draw_table(task.domain, [], parked, columns=console.width, height=teacher.room(*then)))
            console.print(HELP, style="dim", highlight=False)
            if solvable:
                tell(console, "", solvable)
            say(console, "dim", where)
            record = EventRecorder(emit)
            refused = [False]  # whether the last event refused a contradiction: an undo without words then

            def listen(event: object) -> None:
                record(event)  # type: ignore[arg-type]
                if isinstance(event, Undone | NothingTakenBack):  # say exactly what the undo took back
                    # the file has no words for a demonstration given before the questions: the same words
                    took_back = isinstance(event, Undone) and (event.took_back
                                                                or refused[0] and DEMONSTRATION_TAKEN_BACK)
                    tell(console, "yellow", f"took back: {took_back}" if took_back else "Nothing to take back yet.")
                elif isinstance(event, ModelUpdated) and event.contradiction:  # what keeping it cost
                    tell(console, "yellow", f"kept: {event.contradiction.rpartition('; ')[2]}")
                elif isinstance(event, DemonstrationAsked):  # the request says why
                    teacher.why = demonstration_reason(event.confidence, options.confidence_threshold)
                refused[0] = isinstance(event, AnswerGiven) and event.kind == "contradiction" and not event.answer

            session = Session(config, teacher, rngs, listen)
            teacher.table_source = lambda: session.table
            result = session.run()
    except (KeyboardInterrupt, Stopped) as e:
        _ignore_stops()  # after a stop they stay ignored: a repeat must not kill the exit
        why, code = (e.why, e.exit_code) if isinstance(e, Stopped) else ("interrupted", 130)
        left = _unfinished(teacher, len(task.actions))
        say(err(), "", f"{why}; {_kept(path)}" + (f" ({left})" if left else ""))
        raise typer.Exit(code=code) from None
    except SystemExit as e:  # the reader of the screen stopped reading (| head): said where the work is
        if stop_reason(e) is not None:
            say(err(), "", f"{stop_reason(e)}; {_kept(path)}")
        raise
    except AltlError as e:  # a plug-in's mistake, a full disk: the file holds what came before, finished
        if recording and path.exists():
            fail(e, then=f"the session so far is saved in {path}")
        raise
    console.print(learned_table(result))
    for line in summary_lines(result, blind):
        tell(console, "", line)
    if left := _unfinished(teacher, len(task.actions)):
        tell(console, "", f"{left[0].upper()}{left[1:]}.")
    say(console, "", f"Saved to {path}")
    say(console, "", f"Replay it: altl replay {path}")  # a line of its own: a long path wraps, not the command


def _kept(path: Path) -> str:
    """What a stop left of the session, in words (a file stopped before its first message is removed:
    there is no session to speak of)."""
    return f"the session so far is saved in {path}" if path.exists() else "nothing was recorded"


def _unfinished(teacher: TerminalTeacher, steps: int) -> str:
    """What became of a demonstration left midway, in words (``""`` when none was)."""
    return (f"the demonstration under way, {teacher.placed} of {steps} steps, is not kept: a demonstration is "
            "recorded whole" if teacher.placed else "")

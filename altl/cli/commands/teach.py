"""``altl teach``: a person teaches the robot in the terminal; the session is recorded as it goes."""

from __future__ import annotations

import os
import signal
import sys
from pathlib import Path
from typing import Annotated

import typer

from altl.cli.arguments import SetOption, parse_sets
from altl.cli.output import err, fail, out, say
from altl.errors import AltlError


class _Terminated(BaseException):
    """SIGTERM during a session: raised so that the file is finished as on Ctrl-C."""


def _raise_terminated(signum: int, frame: object) -> None:
    raise _Terminated


def teach(
    task: Annotated[str | None, typer.Argument(help="Task file or bundled task name (default: sandwich).")] = None,
    scene: Annotated[
        str | None, typer.Option(help="A scene named in the task file, or 'random'. Default: the first scene.")
    ] = None,
    demos: Annotated[int, typer.Option(min=0, help="Demonstrations you give before the robot asks.")] = 1,
    seed: Annotated[int, typer.Option(help="Seed of the robot's random choices (tie-breaks, query points).")] = 0,
    out_file: Annotated[
        Path | None, typer.Option("--out", metavar="FILE",
                                  help="Session file to write (default: sessions/<time>-<task>.mcap); "
                                  "never overwritten.")
    ] = None,
    sets: SetOption = None,
) -> None:
    """Teach the robot a task by answering its questions in the terminal; the session is recorded.

    Answer y or n; ? explains the question, u undoes the last answer, q ends the session (it is
    saved). A demonstration step is a scene id (3) or a description (large green rectangle),
    optionally with '@ X' for the x offset in cm. Without a terminal the same lines are read from
    stdin: altl teach < answers.txt.
    """
    try:
        _teach(task, scene, demos, seed, out_file, sets)
    except AltlError as e:
        fail(e)


def _teach(task_name: str | None, scene: str | None, demos: int, seed: int, out_file: Path | None,
           sets: list[str] | None) -> None:
    from altl.cli.render import draw_table, learned_table
    from altl.cli.terminal import HELP, TerminalTeacher
    from altl.core.options import task_options
    from altl.core.rngs import make_rngs
    from altl.files.recording import default_session_path, recorded_session
    from altl.files.taskfile import load_task, resolve_task
    from altl.sessions.loop import Session
    from altl.sessions.runs import SessionConfig
    from altl.sessions.wire import EventRecorder
    from altl.world.scenes import default_scene, scene_objects
    from altl.world.table import Table

    task = load_task(resolve_task(task_name))
    options = task_options(task, parse_sets(sets))
    rngs = make_rngs(seed)
    scene_name, objects = scene_objects(task, scene or default_scene(task), rngs.scene, options.scene_objects)
    config = SessionConfig(task, scene_name, objects, options, seed=seed, demos=demos)
    path = (out_file or default_session_path(task.name)).resolve()
    if sys.stdin is None:  # started with stdin closed (<&-): no answers will come, end at once
        sys.stdin = open(os.devnull)  # noqa: SIM115 - stays open for the life of the process
    console = out()
    interactive = sys.stdin.isatty()
    teacher = TerminalTeacher(task, objects, console, echo=not interactive)
    say(console, "bold", f"Teaching {task.name} — {len(task.actions)} actions, bottom of the stack first: "
        + ", ".join(a.label for a in task.actions))
    console.print(draw_table(task.domain, [], Table(task.domain, objects).parked))
    say(console, "dim", HELP)
    say(console, "dim", f"recording to {path}")
    previous = signal.signal(signal.SIGTERM, _raise_terminated)
    try:
        with recorded_session(path) as emit:
            session = Session(config, teacher, rngs, EventRecorder(emit))
            teacher.table_source = lambda: session.table
            result = session.run()
    except KeyboardInterrupt:
        say(err(), "", f"interrupted; the session so far is saved in {path}")
        raise typer.Exit(code=130) from None
    except _Terminated:
        say(err(), "", f"terminated (SIGTERM); the session so far is saved in {path}")
        raise typer.Exit(code=143) from None
    finally:
        signal.signal(signal.SIGTERM, previous)
    console.print(learned_table(result))
    if result.stopped_by.startswith("teacher"):
        why = result.stopped_by.partition(": ")[2] or "stopped"
        say(console, "", f"Session ended by the teacher ({why}) at iteration {session.iteration}, "
            f"after {result.queries['total']} answers.")
    elif result.converged:
        console.print("[green]The robot has learned every action's criteria.[/] No more questions.")
    say(console, "", f"Saved to {path}  (replay it: altl replay {path})")

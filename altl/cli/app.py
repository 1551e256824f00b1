"""The ``altl`` command line (design §6). Parse, build a config, call the library, map errors.

stdout carries results; progress and messages go to stderr. Exit status: 0 success, 1 a run failed
or a replay diverged, 2 bad usage or an invalid input file.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated, Any, NoReturn

import typer
from rich.console import Console

from altl.core.version import __version__
from altl.errors import AltlError, InputError

app = typer.Typer(
    name="altl",
    help="Active task learning: teach a robot a pick-and-place task; it asks the most informative "
    "questions it can (Bullard & Thomaz).",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


def _out() -> Console:
    return Console()


def _err() -> Console:
    return Console(stderr=True)


def fail(error: AltlError) -> NoReturn:
    """Print one clear line for ``error`` on stderr and exit with its code."""
    from rich.markup import escape  # messages quote the user's text and say "[x, z]": not markup

    _err().print(f"[bold red]altl: error:[/] {escape(str(error))}", markup=True, highlight=False, soft_wrap=True)
    raise typer.Exit(code=error.exit_code)


def _version(value: bool) -> None:
    if value:
        print(f"altl {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: Annotated[
        bool, typer.Option("--version", callback=_version, is_eager=True, help="Print the version.")
    ] = False,
) -> None:
    """altl — active task learning."""


def _split(text: str, what: str) -> list[str]:
    items = [s.strip() for s in text.split(",") if s.strip()]
    if not items:
        raise InputError(f"{what} needs at least one value", field=what)
    return items


def parse_noise(text: str) -> list[float]:
    out = []
    for item in _split(text, "--noise"):
        try:
            p = float(item)
        except ValueError:
            raise InputError(f"{item!r} is not a number", field="--noise") from None
        if not 0.0 <= p <= 1.0:
            raise InputError(f"{p} is not a probability in [0, 1]", field="--noise")
        out.append(p)
    return out


def parse_sets(items: list[str] | None) -> dict[str, Any]:
    """``--set name=value`` options: values read as in a task file (``[1.0, 0.5]``, ``true``)."""
    from altl.core.options import Options
    from altl.files.yamlnodes import plain_value

    out: dict[str, Any] = {}
    for item in items or []:
        if "=" not in item:
            raise InputError(f"expected NAME=VALUE, got {item!r}", field="--set")
        name, _, raw = item.partition("=")
        out[name.strip()] = plain_value(raw, f"--set {name.strip()}")
    Options().with_overrides(out)  # validate now: one clear message before any work
    return out


SetOption = Annotated[
    list[str] | None,
    typer.Option(
        "--set",
        metavar="NAME=VALUE",
        help="Override a learner/teacher option, e.g. --set confidence_threshold=0.6 "
        "(see docs/options.md). Repeatable.",
    ),
]


# -- evaluate ------------------------------------------------------------------------------------
@app.command()
def evaluate(
    tasks: Annotated[
        list[str] | None,
        typer.Argument(help="Task files or bundled task names; default: every bundled task.",
                       show_default=False),
    ] = None,
    trials: Annotated[int, typer.Option(min=1, help="Simulated sessions per task and strategy.")] = 1,
    seed: Annotated[int, typer.Option(help="Seed of every random choice; same seed, same runs.")] = 0,
    scene: Annotated[
        str | None,
        typer.Option(help="A scene named in the task file, or 'random' (a new scene per trial). "
                     "Default: the task's first scene."),
    ] = None,
    strategy: Annotated[
        str, typer.Option(help="Query strategies, comma-separated: paper, per-action, label-only, "
                          "feature-only, random, passive.")
    ] = "paper",
    noise: Annotated[
        str, typer.Option(help="Probabilities that the teacher flips a yes/no answer, comma-separated.")
    ] = "0",
    recovery: Annotated[
        str, typer.Option(help="What the learner does on a contradiction: rebuild, none "
                          "(comma-separated to compare).")
    ] = "rebuild",
    demos: Annotated[int, typer.Option(min=0, help="Demonstrations before active learning starts.")] = 1,
    workers: Annotated[int, typer.Option(min=1, help="Worker processes.")] = 1,
    dask: Annotated[
        str | None, typer.Option(help="Run the trials on the Dask cluster at this address "
                                 "(needs altl[dask]).")
    ] = None,
    json_file: Annotated[
        str | None, typer.Option("--json", metavar="FILE", help="Write every run as JSON to FILE "
                                 "('-' for stdout).")
    ] = None,
    record: Annotated[
        Path | None, typer.Option(metavar="DIR", help="Record every run as an MCAP session in DIR.")
    ] = None,
    plot: Annotated[
        Path | None, typer.Option(metavar="FILE.png", help="Plot |V| against answers (and "
                                  "correctness against noise); needs altl[plot].")
    ] = None,
    sets: SetOption = None,
) -> None:
    """Run simulated sessions with the oracle teacher and report them (Table II for one trial,
    a summary for many)."""
    try:
        _evaluate(tasks, trials, seed, scene, strategy, noise, recovery, demos, workers, dask,
                  json_file, record, plot, sets)
    except AltlError as e:
        fail(e)


def _evaluate(tasks, trials, seed, scene, strategy, noise, recovery, demos, workers, dask, json_file,
              record, plot, sets) -> None:
    from altl.cli.render import summary_table, table_two
    from altl.evaluation.runner import Progress, make_specs, report, run_trials
    from altl.files.taskfile import bundled_task_paths, load_task, resolve_task
    from altl.learning.strategies import get_strategy
    from altl.sessions.runs import RECOVERY_RULES
    from altl.world.scenes import check_scene

    paths = [resolve_task(t) for t in tasks] if tasks else bundled_task_paths()
    for p in paths:
        if scene is not None:
            check_scene(load_task(p), scene)
    strategies = _split(strategy, "--strategy")
    for s in strategies:
        get_strategy(s)
    recoveries = _split(recovery, "--recovery")
    for r in recoveries:
        if r not in RECOVERY_RULES:
            raise InputError(f"unknown recovery {r!r} (known: {', '.join(RECOVERY_RULES)})", field="--recovery")
    overrides = parse_sets(sets)
    if record is not None:
        record.mkdir(parents=True, exist_ok=True)
    specs = make_specs(
        [str(p) for p in paths], strategies, parse_noise(noise), trials=trials, seed=seed, scene=scene,
        demos=demos, overrides=overrides, recoveries=recoveries,
        record_dir=str(record) if record else None,
    )
    err = _err()
    from rich.progress import BarColumn, MofNCompleteColumn, TextColumn, TimeRemainingColumn
    from rich.progress import Progress as Bar

    with Bar(TextColumn("evaluating"), BarColumn(), MofNCompleteColumn(), TimeRemainingColumn(),
             console=err, transient=True, disable=len(specs) < 2) as bar:
        job = bar.add_task("runs", total=len(specs))
        runs = run_trials(specs, workers=workers, dask_address=dask,
                          progress=Progress(lambda run: bar.advance(job)))
    doc = report(runs)
    if json_file == "-":
        sys.stdout.write(json.dumps(doc, indent=1) + "\n")
    else:
        out = _out()
        if trials == 1:
            for run in runs:
                out.print(table_two(run, width=out.width))
        else:
            out.print(summary_table(doc["summary"], width=out.width))
        if json_file:
            Path(json_file).write_text(json.dumps(doc, indent=1) + "\n")
            err.print(f"wrote {len(runs)} runs to {json_file}")
    if plot is not None:
        from altl.evaluation.plots import plot_runs

        plot_runs(runs, plot)
        err.print(f"wrote {plot}")
    if not all(r["converged"] for r in runs) and all(p == 0 for p in parse_noise(noise)):
        failed = sum(not r["converged"] for r in runs)
        err.print(f"[yellow]{failed} of {len(runs)} runs did not converge[/]")


# -- validate ------------------------------------------------------------------------------------
@app.command()
def validate(
    files: Annotated[list[Path], typer.Argument(help="Task or domain files to check.", show_default=False)],
) -> None:
    """Check task and domain files; for a task, also simulate its canonical stack and report where
    every action settles (a warning when an expectation mean is more than one std away)."""
    from altl.cli.render import render_check
    from altl.files.taskfile import load_any
    from altl.world.checks import check_loaded

    out, err = _out(), _err()
    bad = 0
    for f in files:
        try:
            out.print(render_check(check_loaded(Path(f), load_any(Path(f)))))
        except AltlError as e:
            bad += 1
            err.print(f"[bold red]altl: error:[/] {e}", highlight=False, soft_wrap=True)
    if bad:
        raise typer.Exit(code=2)


# -- show ----------------------------------------------------------------------------------------
@app.command()
def show(
    task: Annotated[str | None, typer.Argument(help="Task file or bundled task name (default: sandwich).")] = None,
    scene: Annotated[str | None, typer.Option(help="Scene to put on the table ('random' draws one).")] = None,
    seed: Annotated[int, typer.Option(help="Seed for a random scene.")] = 0,
) -> None:
    """Draw a task's scene and its goal stack in the terminal."""
    try:
        from altl.cli.render import render_show

        _out().print(render_show(task, scene, seed))
    except AltlError as e:
        fail(e)


# -- teach ---------------------------------------------------------------------------------------
@app.command()
def teach(
    task: Annotated[str | None, typer.Argument(help="Task file or bundled task name (default: sandwich).")] = None,
    scene: Annotated[
        str | None, typer.Option(help="A scene named in the task file, or 'random'. Default: the first scene.")
    ] = None,
    demos: Annotated[int, typer.Option(min=0, help="Demonstrations you give before the robot asks.")] = 1,
    seed: Annotated[int, typer.Option(help="Seed of the robot's random choices (tie-breaks, query points).")] = 0,
    out: Annotated[
        Path | None, typer.Option(metavar="FILE", help="Session file to write (default: sessions/<time>-<task>.mcap); "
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
        _teach(task, scene, demos, seed, out, sets)
    except AltlError as e:
        fail(e)


def _teach(task_name, scene, demos, seed, out, sets) -> None:
    from altl.cli.render import draw_table, learned_table
    from altl.cli.terminal import HELP, TerminalTeacher
    from altl.core.options import task_options
    from altl.core.rngs import make_rngs
    from altl.files.recording import default_session_path, recorded_session
    from altl.files.taskfile import load_task, resolve_task
    from altl.sessions.loop import Session
    from altl.sessions.runs import SessionConfig
    from altl.world.scenes import default_scene, scene_objects
    from altl.world.table import Table

    task = load_task(resolve_task(task_name))
    options = task_options(task, parse_sets(sets))
    rngs = make_rngs(seed)
    scene_name, objects = scene_objects(task, scene or default_scene(task), rngs.scene, options.scene_objects)
    config = SessionConfig(task, scene_name, objects, options, seed=seed, demos=demos)
    path = out or default_session_path(task.name)
    console = _out()
    interactive = sys.stdin.isatty()
    teacher = TerminalTeacher(task, objects, console, echo=not interactive)
    console.print(f"[bold]Teaching {task.name}[/] — {len(task.actions)} actions, bottom of the stack first: "
                  + ", ".join(a.label for a in task.actions), highlight=False)
    console.print(draw_table(task.domain, [], Table(task.domain, objects).parked))
    console.print(f"[dim]{HELP}[/]", highlight=False)
    console.print(f"[dim]recording to {path}[/]", highlight=False)
    try:
        with recorded_session(path) as emit:
            session = Session(config, teacher, rngs, emit)
            teacher.table_source = lambda: session.table
            result = session.run()
    except KeyboardInterrupt:
        _err().print(f"interrupted; the session so far is saved in {path}")
        raise typer.Exit(code=130) from None
    console.print(learned_table(result))
    if result.stopped_by.startswith("teacher"):
        why = result.stopped_by.partition(": ")[2] or "stopped"
        console.print(f"Session ended by the teacher ({why}) at iteration {session.iteration}, "
                      f"after {result.queries['total']} answers.", highlight=False)
    elif result.converged:
        console.print("[green]The robot has learned every action's criteria.[/] No more questions.")
    console.print(f"Saved to {path}  (replay it: altl replay {path})", highlight=False)


# -- replay --------------------------------------------------------------------------------------
@app.command()
def replay(
    session_file: Annotated[Path, typer.Argument(metavar="SESSION.mcap", help="A recorded session file.")],
    json_out: Annotated[bool, typer.Option("--json", help="Write the session as an evaluate run (JSON) to stdout.")]
    = False,
    step: Annotated[bool, typer.Option("--step", help="Walk through the session one row at a time.")] = False,
) -> None:
    """Replay a recorded session: rebuild the learner, feed it the recorded demonstrations and answers,
    print its Table II, and check that every query and update is the recorded one (exit 1 if not)."""
    try:
        _replay(session_file, json_out, step)
    except AltlError as e:
        fail(e)


def _replay(path: Path, json_out: bool, step: bool) -> None:
    from altl.cli.render import table_two
    from altl.evaluation.runner import run_json
    from altl.sessions.replay import check, replay

    report = replay(path)
    run = run_json(report.result)
    run["session_file"] = str(path)
    err = _err()
    if json_out:
        run["replay"] = {"matches": report.ok, "compared": report.compared, "divergence": report.divergence,
                         "complete": report.record.complete, "end_note": report.record.end_note}
        sys.stdout.write(json.dumps(run, indent=1) + "\n")
    elif step and sys.stdin.isatty():
        _walk(run)
    else:  # --step without a terminal to step in: the whole table at once
        out = _out()
        out.print(table_two(run, title=f"{path} — {run['task']}, scene {run['scene']}, seed {run['seed']}",
                            width=out.width))
    for note in report.notes:
        err.print(f"[yellow]note:[/] {note}", highlight=False)
    check(report)
    err.print(f"[green]replay matches the record[/] ({report.compared} messages compared)", highlight=False)


def _walk(run: dict[str, Any]) -> None:
    from altl.cli.render import table_two

    out = _out()
    n = len(run["trace"])
    for k in range(1, n + 1):
        part = dict(run, trace=run["trace"][:k])
        out.clear()
        out.print(table_two(part, width=out.width))
        if k < n and out.input("[dim]Enter for the next row, q to stop[/] ").strip().lower() == "q":
            return


# -- recover -------------------------------------------------------------------------------------
@app.command()
def recover(
    broken: Annotated[Path, typer.Argument(metavar="BROKEN.mcap", help="A session file cut off by a crash.")],
    fixed: Annotated[Path, typer.Argument(metavar="FIXED.mcap", help="Where to write the repaired file (new).")],
) -> None:
    """Rewrite every complete record of a truncated session file into a valid MCAP file."""
    from altl.files.recording import read_session
    from altl.files.recording import recover as do_recover

    try:
        note = read_session(broken).end_note
        n = do_recover(broken, fixed)
    except AltlError as e:
        fail(e)
    _err().print(f"{broken}: {note}", highlight=False)
    _out().print(f"wrote {n} messages to {fixed}", highlight=False)


def main() -> None:
    """The console-script entry point."""
    app()


if __name__ == "__main__":  # pragma: no cover
    main()

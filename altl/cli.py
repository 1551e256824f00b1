"""The ``altl`` command line (design §6). Parse, build a config, call the library, map errors.

stdout carries results; progress and messages go to stderr. Exit status: 0 success, 1 a run failed
or a replay diverged, 2 bad usage or an invalid input file.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated, Any

import typer
import yaml
from rich.console import Console

from altl import __version__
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


def fail(error: AltlError) -> None:
    """Print one clear line for ``error`` on stderr and exit with its code."""
    _err().print(f"[bold red]altl: error:[/] {error}", markup=True, highlight=False, soft_wrap=True)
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
    """``--set name=value`` options: values read as YAML scalars or lists (``[1.0, 0.5]``)."""
    from altl.options import Options

    out: dict[str, Any] = {}
    for item in items or []:
        if "=" not in item:
            raise InputError(f"expected NAME=VALUE, got {item!r}", field="--set")
        name, _, raw = item.partition("=")
        try:
            value = yaml.safe_load(raw)
        except yaml.YAMLError:
            raise InputError(f"cannot read the value {raw!r}", field=f"--set {name}") from None
        out[name.strip()] = value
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
    from altl.evaluate import Progress, make_specs, report, run_trials
    from altl.render import summary_table, table_two
    from altl.session import RECOVERY_RULES
    from altl.strategies import get_strategy
    from altl.taskfile import bundled_task_paths, load_task, resolve_task

    paths = [resolve_task(t) for t in tasks] if tasks else bundled_task_paths()
    for p in paths:
        task = load_task(p)
        if scene not in (None, "random") and scene not in task.scenes:
            known = ", ".join([*task.scenes, "random"])
            raise InputError(f"task {task.name!r} has no scene {scene!r} (known: {known})", field="--scene")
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
                out.print(table_two(run, locations=out.width >= 110))
        else:
            out.print(summary_table(doc["summary"]))
        if json_file:
            Path(json_file).write_text(json.dumps(doc, indent=1) + "\n")
            err.print(f"wrote {len(runs)} runs to {json_file}")
    if plot is not None:
        from altl.plots import plot_runs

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
    from altl.checks import check_file
    from altl.render import render_check

    out, err = _out(), _err()
    bad = 0
    for f in files:
        try:
            out.print(render_check(check_file(f)))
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
        from altl.render import render_show

        _out().print(render_show(task, scene, seed))
    except AltlError as e:
        fail(e)


def main() -> None:
    """The console-script entry point."""
    app()


if __name__ == "__main__":  # pragma: no cover
    main()

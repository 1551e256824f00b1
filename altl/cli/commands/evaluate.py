"""``altl evaluate``: simulated sessions with the oracle teacher, reported as tables, JSON and plots."""

from __future__ import annotations

import json
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any

import typer

from altl.cli.arguments import (
    PlotOption,
    QueriesCsvOption,
    SetOption,
    count_option,
    file_option,
    parse_noise,
    parse_sets,
    parse_teacher_errors,
    refuse_repeats,
    seed_option,
    split_list,
    teacher_error_option,
)
from altl.cli.output import counted, err, fail, out
from altl.cli.writable import (
    Made,
    check_outputs,
    is_stdout,
    not_stdout,
    shown_target,
    table_target,
    writable_file,
    writable_folder,
    writable_plot,
    write_plot,
)
from altl.core.limits import MAX_DEMOS, MAX_TRIALS, MAX_WORKERS
from altl.core.text import QUIT_SHOWN, one_line
from altl.errors import AltlError, InputError


def evaluate(
    tasks: Annotated[
        list[str] | None,
        typer.Argument(help="Task files or bundled task names; default: every bundled task.",
                       show_default=False),
    ] = None,
    trials: Annotated[int, count_option(1, MAX_TRIALS, "Simulated sessions per task and strategy.")] = 1,
    seed: Annotated[int, seed_option("Seed of every random choice; same seed, same runs.")] = 0,
    scene: Annotated[
        str | None,
        typer.Option(help="A scene named in the task file, or 'random' (a new scene per trial). "
                     "Default: the task's first scene."),
    ] = None,
    strategy: Annotated[
        str, typer.Option(help="Query strategies, comma-separated: {strategies}.")
    ] = "paper",
    teacher: Annotated[
        str, typer.Option(help="The simulated teacher: {teachers}.")
    ] = "oracle",
    noise: Annotated[
        str, typer.Option(help="Probabilities that the teacher flips a yes/no answer, comma-separated.")
    ] = "0",
    teacher_error: Annotated[
        str | None, teacher_error_option("Comma-separated, each beside every --noise. Default: the task's option.")
    ] = None,
    recovery: Annotated[
        str, typer.Option(help="What the learner does on a contradiction: {recovery_rules} "
                          "(comma-separated to compare; see docs/method.md).")
    ] = "rebuild",
    demos: Annotated[int, count_option(0, MAX_DEMOS, "Demonstrations before active learning starts.")] = 1,
    workers: Annotated[int, count_option(1, MAX_WORKERS, "Worker processes.")] = 1,
    dask: Annotated[
        str | None, typer.Option(help="Run the trials on the Dask cluster at this address "
                                 "(needs the extra altl\\[dask]).")
    ] = None,
    json_file: Annotated[
        str | None, file_option("--json", "Write every run as JSON to FILE ('-' for stdout).")
    ] = None,
    record: Annotated[
        Path | None, file_option(None, "Record every run as an MCAP session in DIR.", metavar="DIR")
    ] = None,
    plot: PlotOption = None,
    csv_file: Annotated[
        Path | None, file_option("--csv", "Write one row per run as CSV to FILE ('-' for stdout; columns: "
                                 "docs/evaluate.md).")
    ] = None,
    queries_csv: QueriesCsvOption = None,
    sets: SetOption = None,
) -> None:
    """Run simulated sessions with the oracle teacher (or a plug-in's) and report them (Table II for
    one trial, a summary for many).
    """
    try:
        _evaluate(tasks, trials, seed, scene, strategy, noise, recovery, demos, workers, dask,
                  json_file, record, plot, sets, teacher_error, Tables(csv_file, queries_csv), teacher)
    except AltlError as e:
        fail(e)


@dataclass(frozen=True)
class Tables:
    """Where to write the tidy tables (``None``: not asked for)."""

    runs: Path | None = None
    queries: Path | None = None


def _check_dask(dask_address: str | None) -> None:
    """A missing optional extra is found before the first trial, not after the last (the plot's, as
    ``--plot`` is checked)."""
    if dask_address is not None:
        if not dask_address.strip():
            raise InputError("needs the scheduler's address, e.g. tcp://127.0.0.1:8786", field="--dask")
        try:
            import dask.distributed  # noqa: F401
        except ImportError:
            raise AltlError("--dask needs dask.distributed: python -m pip install 'altl[dask]'") from None


def _check_runnable(path: Path, task: Any, overrides: dict[str, Any]) -> Any:
    """A task that loads but cannot run (a tile off the table, a scene too wide, expectations no
    stack settles in) is an input error at its line, found before the first trial; else its options."""
    from altl.core.options import require_learnable, task_options
    from altl.files.sourcemarks import locate_in
    from altl.world.checks import runnable_problems

    options = task_options(task, overrides)
    require_learnable(task, options)  # as each trial's config would, before the first
    problems = runnable_problems(task, options.accept_radius, options.scene_objects)
    if problems:
        found = problems[0]
        if found.loc[:1] == ("options",) and found.loc[1:2] and found.loc[1] in overrides:  # the value of a --set
            raise InputError(found.message, field=f"--set {found.loc[1]}")
        raise locate_in(path, found)
    return options


def _evaluate(tasks: list[str] | None, trials: int, seed: int, scene: str | None, strategy: str,
              noise: str, recovery: str, demos: int, workers: int, dask: str | None,
              json_file: str | None, record: Path | None, plot: Path | None,
              sets: list[str] | None, teacher_error: str | None = None, tables: Tables | None = None,
              teacher: str = "oracle") -> None:
    from altl.cli.render import summary_table
    from altl.cli.table_two import table_two
    from altl.evaluation.figure_files import csv_path
    from altl.evaluation.runner import make_specs, planned_files
    from altl.evaluation.summary import report, stopped
    from altl.files.recording import file_stem
    from altl.files.taskfile import bundled_task_paths, load_task, read_by, resolve_task
    from altl.learning.recovery import RECOVERY_RULES
    from altl.learning.strategies import get_strategy
    from altl.teachers.registry import teacher_factory
    from altl.world.scenes import check_scene

    paths = [resolve_task(t) for t in tasks] if tasks else bundled_task_paths()
    if tasks:  # two arguments naming one file (sandwich tasks/sandwich.yaml, or a link to it)
        refuse_repeats([p.resolve() for p in paths], tasks, "TASK", [str(p) for p in paths])
    overrides = parse_sets(sets)
    stems: dict[str, Path] = {}
    names: dict[str, Path] = {}
    demo_objects: dict[str, str] = {}  # by task name: what the advice for a teacher that gave up depends on
    for p in paths:
        task = load_task(p)  # read once: every check below is of this task
        demo_objects[task.name] = _check_runnable(p, task, overrides).demo_objects
        if scene is not None:
            check_scene(task, scene)
        if names.setdefault(task.name, p) != p:  # the summary and every table key a task by its name
            raise InputError(f"{names[task.name]} and {p} are both named {task.name!r}, so the summary would pool "
                             "their runs as one task's; give the tasks different names", field="TASK")
        stem = file_stem(task.name)
        if record is not None and stems.setdefault(stem, p) != p:
            raise InputError(f"{stems[stem]} and {p} both name their sessions {stem!r}, so their files would "
                             "clash; give the tasks different names", field="--record")
    strategies = split_list(strategy, "--strategy")
    for s in strategies:
        get_strategy(s)
    teacher_factory(teacher)
    recoveries = split_list(recovery, "--recovery")
    for r in recoveries:
        if r not in RECOVERY_RULES:
            raise InputError(f"unknown recovery {r!r} (known: {', '.join(RECOVERY_RULES)})", field="--recovery")
    noises = parse_noise(noise)
    errors: list[float | None] = [None]
    if teacher_error is not None:
        errors = list[float | None](parse_teacher_errors(teacher_error, overrides))
    tables = tables or Tables()
    not_stdout(record, "--record", "the sessions are files in a folder, not stdout ('-')", "folder")
    specs = make_specs(
        [str(p) for p in paths], strategies, noises, trials=trials, seed=seed, scene=scene,
        demos=demos, overrides=overrides, recoveries=recoveries,
        record_dir=str(record) if record else None, teacher_errors=errors, teacher=teacher,
    )
    piped = check_outputs({"--json": json_file, "--csv": tables.runs, "--queries-csv": tables.queries, "--plot": plot,
                           "--plot's data": None if plot is None else csv_path(plot)},
                          pipes=("--json", "--csv", "--queries-csv"), inputs=[f for p in paths for f in read_by(p)],
                          made=None if record is None else Made("--record", record,
                                                                 lambda: filter(None, planned_files(specs))))
    if json_file is not None and not is_stdout(json_file):
        writable_file(Path(json_file), "--json")
    if plot is not None:
        writable_plot(plot)
    runs_csv, queries_csv = table_target(tables.runs, "--csv"), table_target(tables.queries, "--queries-csv")
    if record is not None:
        writable_folder(record, "--record")
    _check_dask(dask)
    from altl.evaluation.runner import TrialsStopped

    stop: TrialsStopped | None = None
    try:
        runs = _run(specs, workers, dask)
    except TrialsStopped as e:  # Ctrl-C, SIGTERM or a lost worker: report what finished, then exit
        stop, runs = e, e.runs
    doc = report(runs)
    if stop is not None:
        doc["partial"] = True
    messages, nothing = err(), stop is not None and not runs  # nothing finished: no table to show
    if is_stdout(json_file):  # stopped before any run finished too: the partial document, with no runs
        sys.stdout.write(json.dumps(doc, indent=1) + "\n")
    elif not piped and not nothing:  # a table on stdout is written below, alone
        console = out()
        if trials == 1:
            for run in runs:
                console.print(table_two(run))
        else:
            console.print(summary_table(doc["summary"]))
    if json_file is not None and not is_stdout(json_file):
        from altl.files.replacing import replacing

        with replacing(json_file) as part:  # an earlier file stays whole if this one cannot be written
            part.write_text(json.dumps(doc, indent=1) + "\n")
        kind = f"{counted(len(runs), 'finished run')} (partial)" if stop else counted(len(runs), "run")
        messages.print(f"wrote {kind} to {json_file}", highlight=False, markup=False)
    if tables.runs is not None or tables.queries is not None:
        from altl.evaluation.tables import write_run_tables

        write_run_tables(runs, runs_csv, queries_csv)
        for what, path in (("runs", tables.runs), ("questions", tables.queries)):
            if path is not None:
                messages.print(f"wrote the {what} table to {shown_target(path)}", highlight=False, markup=False)
    if record is not None:  # one file a finished run
        recorded = counted(sum(1 for r in runs if r.get("session_file")), "session file")
        messages.print(f"recorded {recorded} in {record}", highlight=False, markup=False)
    if stop is not None:
        raise stop
    if plot is not None:
        write_plot(runs, plot)
    # A learner that allows for errors stops when it is sure enough ("confident"), by design, with
    # hypotheses left: only the runs that stopped otherwise, unsure, are worth a warning (those the
    # teacher stopped are the line below's).
    failed = sum(not r["converged"] and r["stopped_by"] != "confident" and not stopped(r) for r in runs)
    if failed and all(p == 0 for p in noises):
        messages.print(f"[yellow]{failed} of {len(runs)} runs did not converge[/]")
    gave_up = [r for r in runs if r["stopped_by"].startswith("teacher")]
    if gave_up:  # reported and written with the rest; the batch is not lost for them
        from altl.teachers.oracle import gave_up_advice

        first = gave_up[0]
        advice = gave_up_advice(first["stopped_by"], demo_objects.get(first["task"], "keep"))
        said = one_line(first["stopped_by"].removeprefix("teacher: "), QUIT_SHOWN)  # --json, --csv: kept whole
        raise AltlError(f"{len(gave_up)} of {len(runs)} runs stopped because the simulated teacher did; the first, "
                        f"{first['task']} {first['strategy']} trial {first['trial']}: {said}"
                        + (f" ({advice})" if advice else ""))


def _run(specs: list[Any], workers: int, dask: str | None) -> list[dict[str, Any]]:
    from rich.progress import BarColumn, MofNCompleteColumn, TextColumn, TimeRemainingColumn
    from rich.progress import Progress as Bar

    from altl.evaluation.runner import Progress, run_trials

    console = err()  # off a terminal a transient bar shows nothing, but would leave a blank line
    with Bar(TextColumn("evaluating"), BarColumn(), MofNCompleteColumn(), TimeRemainingColumn(),
             console=console, transient=True, disable=len(specs) < 2 or not console.is_terminal) as bar:
        job = bar.add_task("runs", total=len(specs))
        return run_trials(specs, workers=workers, dask_address=dask,
                          progress=Progress(lambda run: bar.advance(job)))

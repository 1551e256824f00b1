"""Batch runs with the simulated teacher: one ``TrialSpec`` per session, run here, in workers or on Dask.

A trial is described by a picklable ``TrialSpec`` and computed by ``run_trial`` alone, so trials
can run in any process (``--workers``) or on a cluster and still give the same runs for a seed.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from altl.core.domain import Task
from altl.core.options import task_options
from altl.core.rngs import Rngs, make_rngs
from altl.errors import AltlError, InputError, PluginError, SessionFileExists
from altl.evaluation.pool import TrialsStopped, run_in_pool, stopped, stops_on_signals
from altl.evaluation.session_files import check_free, remove_unkept
from altl.sessions.loop import Session
from altl.sessions.runjson import run_json
from altl.sessions.runs import SessionConfig, SessionResult
from altl.sessions.wire import EventRecorder
from altl.teachers import NoisyTeacher, Teacher
from altl.teachers.registry import make_teacher
from altl.world.scenes import default_scene, scene_objects


@dataclass(frozen=True)
class TrialSpec:
    """One simulated session: which task, strategy, noise, scene and seed."""

    task_path: str
    strategy: str = "paper"
    noise: float = 0.0
    scene: str | None = None
    seed: int = 0
    trial: int = 0
    demos: int = 1
    overrides: tuple[tuple[str, Any], ...] = ()
    recovery: str = "rebuild"
    record_dir: str | None = None
    teacher_error: float | None = None  # ε the learner assumes; None: the task's and --set's
    teacher: str = "oracle"  # the simulated teacher, by name (altl.teachers.registry): built-in or plug-in


_TASKS: dict[str, tuple[list[Path], object, Task]] = {}  # by path: the files read, as they were, and the task


def _stamp(paths: list[Path]) -> object:
    """What tells an edited file: each one's inode, size and modification time (``None``: one is unreadable)."""
    try:
        return [(s.st_dev, s.st_ino, s.st_size, s.st_mtime_ns) for s in map(os.stat, paths)]
    except (OSError, ValueError):
        return None


def _task(path: str) -> Task:
    """The task file at ``path``, read once per process while neither it nor its domain file changes: a
    notebook's next batch after an edit reads the edit."""
    from altl.files.taskfile import load_task, read_by

    cached = _TASKS.get(path)
    if cached is None or cached[1] is None or _stamp(cached[0]) != cached[1]:
        paths = read_by(path)
        stamp = _stamp(paths)  # before reading: an edit made meanwhile is read next time
        _TASKS[path] = paths, stamp, load_task(Path(path))
    return _TASKS[path][2]


def build_config(spec: TrialSpec, task: Task) -> tuple[SessionConfig, Rngs]:
    """The session config of a trial, and its generators."""
    overrides = dict(spec.overrides)
    if spec.teacher_error is not None:
        overrides["teacher_error"] = spec.teacher_error
    options = task_options(task, overrides)
    rngs = make_rngs(spec.seed, spec.trial)
    scene_name, scene = scene_objects(task, spec.scene or default_scene(task), rngs.scene,
                                     options.scene_objects)
    config = SessionConfig(
        task=task, scene_name=scene_name, scene=scene, options=options, strategy=spec.strategy,
        seed=spec.seed, trial=spec.trial, demos=spec.demos, noise=spec.noise, recovery=spec.recovery,
    )
    return config, rngs


def run_trial(spec: TrialSpec) -> dict[str, Any]:
    """Run one trial and return its run JSON (see ``altl.sessions.runjson``), with ``teacher``:
    the simulated teacher's name, and ``teacher_id``: whom a plug-in teacher stands for (else None)."""
    task = _task(spec.task_path)
    try:
        return _run(spec, task)
    except InputError as e:  # found in this trial alone (a random scene too wide to park): say which
        raise InputError(f"{e.message} ({_describe_spec(spec)})", where=e.where, field=e.field) from None


def _run(spec: TrialSpec, task: Task) -> dict[str, Any]:
    config, rngs = build_config(spec, task)
    try:
        teacher: Teacher = make_teacher(spec.teacher, task, config.options, rngs.teacher)
    except PluginError as e:  # made for each trial: say which, as the session does of what follows
        raise e.within(f"{task.name}, trial {spec.trial}") from e.__cause__
    if spec.noise > 0:
        teacher = NoisyTeacher(teacher, spec.noise, rngs.teacher)  # the teacher's generator: same draws
    if spec.record_dir:
        from altl.evaluation.session_files import session_name
        from altl.files.recording import recorded_session

        # A trial cut off leaves its file finished; run_trials removes the files of the runs it does not keep.
        path = Path(spec.record_dir) / session_name(spec, task.name)
        with recorded_session(path) as emit:
            result = Session(config, teacher, rngs, EventRecorder(emit)).run()
        return _finished(result, spec, teacher, str(path))
    return _finished(Session(config, teacher, rngs).run(), spec, teacher)


def _finished(result: SessionResult, spec: TrialSpec, teacher: Teacher, session_file: str | None = None
              ) -> dict[str, Any]:
    if result.stopped_by == "max-undos":  # only a plug-in teacher undoes, and one that reaches the cap has a bug
        cap = result.config.options.max_undos
        raise PluginError(f"plug-in teacher {spec.teacher!r} undid {cap} times in one session, the most max_undos "
                          "allows: a simulated teacher that keeps undoing never lets its session end (--set "
                          "max_undos=N allows more, if it means to)").within(f"{result.config.task.name}, trial "
                                                                            f"{spec.trial}")
    run = run_json(result, task_path=spec.task_path)
    if session_file is not None:
        run["session_file"] = session_file
    run["teacher"] = spec.teacher
    run["teacher_id"] = getattr(teacher, "teacher_id", None)  # a plug-in's, as its session file records it
    return run


def make_specs(
    task_paths: Sequence[str],
    strategies: Sequence[str],
    noises: Sequence[float],
    *,
    trials: int,
    seed: int,
    scene: str | None,
    demos: int,
    overrides: dict[str, Any] | None = None,
    recoveries: Sequence[str] = ("rebuild",),
    record_dir: str | None = None,
    teacher_errors: Sequence[float | None] = (None,),
    teacher: str = "oracle",
) -> list[TrialSpec]:
    """Every (task, strategy, noise, assumed teacher error, recovery, trial): the same trial number
    sees the same scene and teacher draws whatever the strategy, so strategies are compared on
    equal terms. Every recovery rule runs at every noise level: without noise ``none`` and ``rebuild``
    meet no contradiction from the oracle (they give the same runs), but ``verify`` still asks its
    checking demonstration, and a plug-in teacher may err without ``--noise``. ``InputError`` for what
    no trial could run: a string where a list is meant, a noise outside [0, 1], a count below 0, an
    unknown strategy or recovery rule (a task file and a scene are read as each trial loads them)."""
    from altl.learning.recovery import RECOVERY_RULES
    from altl.learning.strategies import get_strategy

    lists = {"task_paths": task_paths, "strategies": strategies, "noises": noises, "recoveries": recoveries,
             "teacher_errors": teacher_errors}
    for name, given in lists.items():
        if isinstance(given, str):
            raise InputError(f"is a list, got the string {given!r:.60}", field=name)
    for name, count in (("trials", trials), ("demos", demos)):
        if count < 0:
            raise InputError(f"must be 0 or more, got {count}", field=name)
    for p in noises:
        if not 0.0 <= p <= 1.0:  # NaN too
            raise InputError(f"{p} is not a probability in [0, 1]", field="noises")
    for s in strategies:
        get_strategy(s)
    for r in recoveries:
        if r not in RECOVERY_RULES:
            raise InputError(f"unknown recovery {r!r} (known: {', '.join(RECOVERY_RULES)})", field="recoveries")
    ov = tuple(sorted((overrides or {}).items()))
    return [
        TrialSpec(p, s, n, scene, seed, t, demos, ov, r, record_dir, e, teacher)
        for p in task_paths
        for s in strategies
        for n in noises
        for e in teacher_errors
        for r in recoveries
        for t in range(trials)
    ]


@dataclass
class Progress:
    """A progress callback: ``advance(run)`` after each finished trial."""

    advance: Callable[[dict[str, Any]], None] = field(default=lambda run: None)


def _for_workers(spec: TrialSpec) -> TrialSpec:
    """``spec`` with absolute paths: a Dask worker reads and writes from its own working directory."""
    record = str(Path(spec.record_dir).absolute()) if spec.record_dir else None
    return replace(spec, task_path=str(Path(spec.task_path).absolute()), record_dir=record)


def _as_given(specs: Sequence[TrialSpec], advance: Callable[[dict[str, Any]], None]
              ) -> Callable[[dict[str, Any]], None]:
    """``advance``, after naming a worker's run's files as the command line did (``_for_workers``)."""
    given = {str(Path(s.task_path).absolute()): s.task_path for s in specs}

    def named(run: dict[str, Any]) -> None:
        run["task_file"] = given.get(run["task_file"], run["task_file"])
        if run.get("session_file") and specs[0].record_dir:  # one --record folder for the batch
            run["session_file"] = str(Path(specs[0].record_dir) / Path(run["session_file"]).name)
        advance(run)
    return named


def _describe_spec(spec: TrialSpec) -> str:
    return f"{Path(spec.task_path).stem} {spec.strategy} noise {spec.noise:g} trial {spec.trial}"


def planned_files(specs: Sequence[TrialSpec]) -> list[Path | None]:
    """The session file each spec records to (``None``: not recorded), as the trial will name it."""
    from altl.evaluation.session_files import session_name

    return [Path(s.record_dir) / session_name(s, _task(s.task_path).name) if s.record_dir else None for s in specs]


def run_trials(specs: Sequence[TrialSpec], workers: int = 1, progress: Progress | None = None,
               dask_address: str | None = None) -> list[dict[str, Any]]:
    """Run every spec; the runs come back in spec order whatever the workers.

    Every session file the specs record to is named first, and the batch is refused before any
    trial when one of them exists (``SessionFileExists``). Ctrl-C and SIGTERM stop at once (workers
    are ended, queued trials dropped, on a Dask cluster released), a worker process that dies stops
    the rest, and so does an error in a trial (a session file made by someone else since the check,
    a full disk): each raises ``TrialsStopped`` carrying the runs that finished, and the session
    files of the trials not kept are removed.
    """
    progress = progress or Progress()
    if workers < 1:
        raise InputError(f"needs at least 1 worker, got {workers}", field="workers")
    if workers > 1 or dask_address is not None:
        _seen_elsewhere(specs)
    files = planned_files(specs)
    check_free(files)
    runs: list[dict[str, Any] | None] = [None] * len(specs)
    started = [False] * len(specs)  # whether a trial may have begun (and made its file)
    foreign: set[str] = set()
    try:
        with stops_on_signals(runs):
            try:
                _run_all(specs, workers, progress, dask_address, runs, started)
            except TrialsStopped:
                raise
            except AltlError as e:  # a trial's own error: the finished runs are kept, as on Ctrl-C
                if isinstance(e, SessionFileExists):
                    foreign.add(e.path)
                raise stopped(str(e), runs, e.exit_code, sep="; ") from e  # the cause: a plug-in's traceback
    except TrialsStopped:
        remove_unkept(files, runs, started, foreign)
        raise
    return [r for r in runs if r is not None]


def _seen_elsewhere(specs: Sequence[TrialSpec]) -> None:
    """``InputError`` when a spec's strategy or teacher was registered in this process only
    (``register_strategy``, ``register_teacher``): a worker process or a Dask worker does not know it."""
    from altl.learning import strategies
    from altl.teachers import registry

    for spec in specs:
        for kind, name, known, built_in in (("strategy", spec.strategy, strategies.STRATEGIES, strategies.BUILT_IN),
                                            ("teacher", spec.teacher, registry.TEACHERS, registry.BUILT_IN)):
            if name in known and name not in built_in:
                raise InputError(f"the {kind} {name!r} is registered in this process (register_{kind}), which worker "
                                 "processes do not see: run it with one worker, or install it as a plug-in")


def _run_all(specs: Sequence[TrialSpec], workers: int, progress: Progress, dask_address: str | None,
             runs: list[dict[str, Any] | None], started: list[bool]) -> None:
    if dask_address:
        from altl.evaluation.distributed import run_on_dask

        run_on_dask(run_trial, [_for_workers(s) for s in specs], dask_address, runs,
                    _as_given(specs, progress.advance), _describe_spec, started)
    elif workers <= 1:
        for k, spec in enumerate(specs):
            started[k] = True
            run = runs[k] = run_trial(spec)
            progress.advance(run)
    else:
        run_in_pool(run_trial, specs, workers, runs, progress.advance, _describe_spec, started)


__all__ = ["Progress", "TrialSpec", "TrialsStopped", "build_config", "make_specs", "planned_files", "run_trial",
           "run_trials"]

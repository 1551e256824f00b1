"""Batch runs with the simulated teacher: one ``TrialSpec`` per session, run here, in workers or on Dask.

A trial is described by a picklable ``TrialSpec`` and computed by ``run_trial`` alone, so trials
can run in any process (``--workers``) or on a cluster and still give the same runs for a seed.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from altl.core.domain import Task
from altl.core.options import task_options
from altl.core.rngs import Rngs, make_rngs
from altl.evaluation.pool import TrialsStopped, run_in_pool, stops_on_signals
from altl.sessions.loop import Session
from altl.sessions.runjson import run_json
from altl.sessions.runs import SessionConfig, SessionResult
from altl.sessions.wire import EventRecorder
from altl.teachers import NoisyTeacher, Teacher
from altl.teachers.registry import make_teacher
from altl.world.scenes import default_scene, scene_objects

if TYPE_CHECKING:
    pass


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


_TASKS: dict[str, Task] = {}


def _task(path: str) -> Task:
    from altl.files.taskfile import load_task

    if path not in _TASKS:
        _TASKS[path] = load_task(Path(path))
    return _TASKS[path]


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
    the simulated teacher's name."""
    task = _task(spec.task_path)
    config, rngs = build_config(spec, task)
    teacher: Teacher = make_teacher(spec.teacher, task, config.options, rngs.teacher)
    if spec.noise > 0:
        teacher = NoisyTeacher(teacher, spec.noise, rngs.teacher)  # the teacher's generator: same draws
    if spec.record_dir:
        from altl.files.recording import file_stem, recorded_session

        eps = "" if spec.teacher_error is None else f"-e{spec.teacher_error:g}"
        who = "" if spec.teacher == "oracle" else f"-{spec.teacher}"
        rule = "" if spec.recovery == "rebuild" else f"-r{spec.recovery}"  # rules compared side by side
        stem = file_stem(f"{task.name}-{spec.strategy}{who}")
        name = f"{stem}-n{spec.noise:g}{eps}{rule}-s{spec.seed}-t{spec.trial:04d}.mcap"
        path, created = Path(spec.record_dir) / name, False
        try:
            with recorded_session(path) as emit:
                created = True
                result = Session(config, teacher, rngs, EventRecorder(emit)).run()
            return _finished(result, spec, str(path))
        except BaseException:  # Ctrl-C too: a trial that is not kept leaves no file of its own behind
            if created:
                path.unlink(missing_ok=True)
            raise
    return _finished(Session(config, teacher, rngs).run(), spec)


def _finished(result: SessionResult, spec: TrialSpec, session_file: str | None = None) -> dict[str, Any]:
    run = run_json(result, task_path=spec.task_path)
    if session_file is not None:
        run["session_file"] = session_file
    run["teacher"] = spec.teacher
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
    equal terms. Without noise only the first recovery rule runs (there is nothing to recover)."""
    ov = tuple(sorted((overrides or {}).items()))
    return [
        TrialSpec(p, s, n, scene, seed, t, demos, ov, r, record_dir, e, teacher)
        for p in task_paths
        for s in strategies
        for n in noises
        for e in teacher_errors
        for r in (recoveries if n > 0 else recoveries[:1])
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


def run_trials(specs: Sequence[TrialSpec], workers: int = 1, progress: Progress | None = None,
               dask_address: str | None = None) -> list[dict[str, Any]]:
    """Run every spec; the runs come back in spec order whatever the workers.

    Ctrl-C and SIGTERM stop at once (workers are ended, queued trials dropped, on a Dask cluster
    released) and a worker process that dies stops the rest: each raises ``TrialsStopped`` carrying
    the runs that finished.
    """
    progress = progress or Progress()
    runs: list[dict[str, Any] | None] = [None] * len(specs)
    with stops_on_signals(runs):
        if dask_address:
            from altl.evaluation.distributed import run_on_dask

            run_on_dask(run_trial, [_for_workers(s) for s in specs], dask_address, runs,
                        _as_given(specs, progress.advance), _describe_spec)
        elif workers <= 1:
            for k, spec in enumerate(specs):
                run = runs[k] = run_trial(spec)
                progress.advance(run)
        else:
            run_in_pool(run_trial, specs, workers, runs, progress.advance, _describe_spec)
    return [r for r in runs if r is not None]


__all__ = ["Progress", "TrialSpec", "TrialsStopped", "build_config", "make_specs", "run_trial", "run_trials"]
